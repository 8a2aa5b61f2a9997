#include "snell/lights/light.h"

#include <cmath>

#include "snell/geometry/shape.h"
#include "snell/image/image.h"
#include "snell/math/frame.h"
#include "snell/sampling/warp.h"
#include "snell/shading/material.h"
#include "snell/spectrum/color_space.h"

namespace snell {

Color Light::spectrum_rgb() const {
    if (!spectrum_) return Color(1);
    return xyz_to_rgb(ColorSpace::kSrgb) * spectrum_to_xyz(*spectrum_);
}

Color ShapeLight::spectral(const Color& value, const SampledWavelengths& lambda) const {
    return material_->spectral_emission(value, lambda);
}

Color Light::spectral(const Color& value, const SampledWavelengths& lambda) const {
    if (!spectrum_) return lambda.illuminant(value);
    double m = rgb_.max_component();
    if (!(m > 0)) return {};
    return lambda.unbounded(tint_) * lambda.sample(*spectrum_) *
           (value.max_component() / m);
}
namespace {

bool toward(const Point3& from, const Point3& to, const Color& e, const Attenuation& att,
            LightSample* s) {
    Vector3 d = to - from;
    double dist = length(d);
    if (dist == 0) return false;
    s->wi = d / dist;
    s->distance = dist;
    s->radiance = e * att.at(dist);
    return true;
}

// Radiance arriving at ctx from a point source of intensity I at p (I / d^2).
std::optional<LightLiSample> point_sample(const LightSampleContext& ctx, const Point3& p,
                                          const Color& intensity) {
    Vector3 d = p - ctx.p;
    double d2 = length_squared(d);
    if (!(d2 > 0)) return std::nullopt;
    double dist = std::sqrt(d2);
    return LightLiSample{intensity / d2, d / dist, 1, p, dist};
}

// cos(max(0, a - b)) and sin(max(0, a - b)) from the sines and cosines of a and b.
double cos_sub_clamped(double sin_a, double cos_a, double sin_b, double cos_b) {
    if (cos_a > cos_b) return 1;
    return cos_a * cos_b + sin_a * sin_b;
}
double sin_sub_clamped(double sin_a, double cos_a, double sin_b, double cos_b) {
    if (cos_a > cos_b) return 0;
    return sin_a * cos_b - cos_a * sin_b;
}

double safe_acos(double x) { return std::acos(std::clamp(x, -1.0, 1.0)); }

// The factor by which the affine map m scales the area of a surface element whose unit
// normal (before the map) is n: |det M| |M^-T n|.
double area_scale(const Transform& m, const Normal3& n) {
    const auto& a = m.matrix().m;
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                 a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    return std::abs(det) * length(m(n));
}

Vector3 rotate_about(const Vector3& v, const Vector3& axis, double angle) {
    Vector3 k = normalize(axis);
    double c = std::cos(angle), s = std::sin(angle);
    return v * c + cross(k, v) * s + k * (dot(k, v) * (1 - c));
}

}  // namespace

// --- light bounds (pbrt-v4's LightBounds and DirectionCone) ---

void LightBounds::prepare() {
    center_ = bounds.centroid();
    radius2_ = length_squared(bounds.diagonal()) / 4;
    diag_half_ = std::sqrt(radius2_);
    sin_theta_o_ = safe_sqrt(1 - cos_theta_o * cos_theta_o);
}

double LightBounds::importance(const Point3& p, const Normal3& n) const {
    if (radius2_ < 0) {
        LightBounds b = *this;
        b.prepare();
        return b.importance(p, n);
    }
    const Point3& pc = center_;
    double dc2 = length_squared(p - pc);
    // The squared distance: pbrt-v4 takes the centre's, which makes a large node near p
    // look as dim as if all its lights sat at its centre; the nearest point's makes it
    // look as bright as if they sat there. Their geometric mean estimates the sum of
    // 1 / d^2 over a node's lights better than either (on ten thousand lights over a
    // plane, the relative error at 4 samples fell from 0.27 with the centre and 0.14
    // with the nearest point to 0.09: src/snell/integrators/integrator_test.cpp). The
    // floor is pbrt-v4's guard against the singularity, half the diagonal (a length, as
    // there).
    double q2 = 0;
    for (int a = 0; a < 3; ++a) {
        double v = std::max({bounds.lo[a] - p[a], 0.0, p[a] - bounds.hi[a]});
        q2 += v * v;
    }
    double d2 = std::max(std::sqrt(q2 * dc2), diag_half_);
    if (!(d2 > 0)) d2 = 1e-30;
    Vector3 wi = p - pc;
    double l = std::sqrt(dc2);
    wi = l > 0 ? wi / l : Vector3(0, 0, 1);
    double cos_w = dot(w, wi);
    if (two_sided) cos_w = std::abs(cos_w);
    double sin_w = safe_sqrt(1 - cos_w * cos_w);
    // The cone of directions the box subtends from p.
    double cos_b = -1, sin_b = 0;
    if (dc2 > radius2_) {
        double s2 = radius2_ / dc2;
        cos_b = safe_sqrt(1 - s2);
        sin_b = std::sqrt(s2);
    }
    double sin_o = sin_theta_o_;
    double cos_x = cos_sub_clamped(sin_w, cos_w, sin_o, cos_theta_o);
    double sin_x = sin_sub_clamped(sin_w, cos_w, sin_o, cos_theta_o);
    double cos_p = cos_sub_clamped(sin_x, cos_x, sin_b, cos_b);
    if (cos_p <= cos_theta_e) return 0;
    double imp = phi * cos_p / d2;
    if (n.x != 0 || n.y != 0 || n.z != 0) {
        double cos_i = absdot(wi, n), sin_i = safe_sqrt(1 - cos_i * cos_i);
        imp *= cos_sub_clamped(sin_i, cos_i, sin_b, cos_b);
    }
    return std::max(0.0, imp);
}

LightBounds unite(const LightBounds& a, const LightBounds& b) {
    if (a.phi == 0) return b;
    if (b.phi == 0) return a;
    LightBounds r;
    r.bounds = unite(a.bounds, b.bounds);
    r.phi = a.phi + b.phi;
    r.two_sided = a.two_sided || b.two_sided;
    r.cos_theta_e = std::min(a.cos_theta_e, b.cos_theta_e);
    // The smallest cone holding both cones of normals.
    double ta = safe_acos(a.cos_theta_o), tb = safe_acos(b.cos_theta_o);
    double td = safe_acos(dot(a.w, b.w));
    if (std::min(td + tb, kPi) <= ta) {
        r.w = a.w, r.cos_theta_o = a.cos_theta_o;
    } else if (std::min(td + ta, kPi) <= tb) {
        r.w = b.w, r.cos_theta_o = b.cos_theta_o;
    } else {
        double to = (ta + td + tb) / 2;
        Vector3 axis = cross(a.w, b.w);
        if (to >= kPi || length_squared(axis) == 0) {
            r.w = a.w, r.cos_theta_o = -1;
        } else {
            r.w = normalize(rotate_about(a.w, axis, to - ta));
            r.cos_theta_o = std::cos(to);
        }
    }
    return r;
}

// --- point ---

bool PointLight::sample(const Point3& p, int, double, double, LightSample* s) const {
    return toward(p, p_, e_, att_, s);
}

std::optional<LightLiSample> PointLight::sample_li(const LightSampleContext& ctx,
                                                   Point2) const {
    return point_sample(ctx, p_, e_);
}

std::optional<LightBounds> PointLight::bounds() const {
    LightBounds b;
    b.bounds = Bounds3(p_);
    b.phi = (e_ * (4 * kPi)).average();
    b.cos_theta_o = -1;  // every direction
    b.cos_theta_e = 0;
    return b;
}

// --- directional ---

bool DirectionalLight::sample(const Point3&, int, double, double, LightSample* s) const {
    s->wi = to_light_;
    s->distance = std::numeric_limits<double>::infinity();
    s->radiance = e_;
    return true;
}

std::optional<LightLiSample> DirectionalLight::sample_li(const LightSampleContext& ctx,
                                                         Point2) const {
    return LightLiSample{e_, to_light_, 1, ctx.p + to_light_ * (2 * scene_radius_),
                         kInfinity};
}

void DirectionalLight::preprocess(const Bounds3& b) {
    if (!b.empty() && b.is_finite()) {
        scene_radius_ = std::max(1e-9, length(b.diagonal()) / 2);
        center_ = b.centroid();
    }
}

// --- spot ---

SpotLight::SpotLight(const Point3& p, const Vector3& direction, double angle_deg,
                     double falloff, const Color& e, Attenuation a, double inner_deg)
    : Light(LightType::kDeltaPosition),
      p_(p),
      axis_(normalize(direction)),
      cos_angle_(std::cos(radians(angle_deg))),
      falloff_(falloff),
      cos_inner_(inner_deg >= 0 ? std::cos(radians(inner_deg)) : 2),
      e_(e),
      att_(a) {}

double SpotLight::profile(double c) const {
    if (c < cos_angle_) return 0;
    if (cos_inner_ <= 1) {
        if (c >= cos_inner_) return 1;
        double t = (c - cos_angle_) / (cos_inner_ - cos_angle_);
        return t * t * (3 - 2 * t);
    }
    return std::pow(c, falloff_);
}

bool SpotLight::sample(const Point3& p, int, double, double, LightSample* s) const {
    if (!toward(p, p_, e_, att_, s)) return false;
    double c = -dot(s->wi, axis_);
    if (c < cos_angle_) return false;
    s->radiance *= profile(c);
    return true;
}

std::optional<LightLiSample> SpotLight::sample_li(const LightSampleContext& ctx,
                                                  Point2) const {
    auto s = point_sample(ctx, p_, e_);
    if (!s) return s;
    double f = profile(-dot(s->wi, axis_));
    if (f == 0) return std::nullopt;
    s->L *= f;
    return s;
}

Color SpotLight::power() const {
    // The smoothstep averages 1/2 over [cos_outer, cos_inner] (pbrt-v4's SpotLight).
    if (cos_inner_ <= 1)
        return e_ * (2 * kPi * ((1 - cos_inner_) + (cos_inner_ - cos_angle_) / 2));
    // 2 pi times the integral of cos^f over [cos_angle, 1].
    double c = std::max(0.0, cos_angle_);
    double integral = (1 - std::pow(c, falloff_ + 1)) / (falloff_ + 1);
    if (cos_angle_ < 0) integral += 0;  // beyond 90 degrees the profile is cos^f < 0
    return e_ * (2 * kPi * integral);
}

std::optional<LightBounds> SpotLight::bounds() const {
    LightBounds b;
    b.bounds = Bounds3(p_);
    b.phi = power().average();
    b.w = axis_;
    b.cos_theta_o = cos_angle_;
    b.cos_theta_e = std::cos(1e-3);  // nothing past the cone
    return b;
}

// --- area (the chapter's rectangle) ---

AreaLight::AreaLight(const Point3& corner, const Vector3& u, const Vector3& v,
                     const Color& e, int samples, Attenuation a, bool two_sided)
    : Light(LightType::kArea),
      corner_(corner),
      u_(u),
      v_(v),
      e_(e),
      samples_(samples),
      att_(a),
      two_sided_(two_sided) {
    nx_ = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(samples)))));
    ny_ = (samples + nx_ - 1) / nx_;
}

bool AreaLight::sample(const Point3& p, int k, double u1, double u2,
                       LightSample* s) const {
    double a = 0.5, b = 0.5;
    if (samples_ > 1) {
        a = (k % nx_ + u1) / nx_;
        b = (k / nx_ + u2) / ny_;
    }
    if (!toward(p, corner_ + u_ * a + v_ * b, e_, att_, s)) return false;
    s->radiance = s->radiance / samples_;
    return true;
}

// --- an emitting shape ---

ShapeLight::ShapeLight(const Shape* shape, uint32_t prim, const Material* material,
                       std::shared_ptr<const Transform> world_from_shape)
    : Light(LightType::kArea),
      shape_(shape),
      prim_(prim),
      material_(material),
      xf_(std::move(world_from_shape)) {
    if (xf_) {
        inv_ = xf_->inverse();
        const auto& m = xf_->matrix().m;
        Vector3 c[3];
        for (int j = 0; j < 3; ++j) c[j] = {m[0][j], m[1][j], m[2][j]};
        double l0 = length_squared(c[0]);
        for (int j = 0; j < 3; ++j) {
            if (std::abs(length_squared(c[j]) - l0) > 1e-12 * l0) similar_ = false;
            if (std::abs(dot(c[j], c[(j + 1) % 3])) > 1e-12 * l0) similar_ = false;
        }
    }
    // The area as E[1 / pdf] over a fixed stratified set of area samples.
    double sum = 0;
    int n = 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            auto s = shape_->sample_area(prim_, {(i + 0.5) / 4, (j + 0.5) / 4});
            if (!s || !(s->pdf > 0)) continue;
            double scale = xf_ ? area_scale(*xf_, s->isect.geometric_normal) : 1;
            sum += scale / s->pdf;
            ++n;
        }
    area_ = n ? sum / n : 0;
}

void ShapeLight::to_world(IsectPoint* i) const {
    if (!xf_) return;
    i->point = (*xf_)(i->point);
    i->normal = normalize((*xf_)(i->normal));
    i->geometric_normal = normalize((*xf_)(i->geometric_normal));
    i->dpdu = (*xf_)(i->dpdu);
    i->dpdv = (*xf_)(i->dpdv);
}

IsectPoint ShapeLight::to_shape_frame(const IsectPoint& w) const {
    IsectPoint i = w;
    if (!xf_) return i;
    i.point = inv_(w.point);
    i.normal = normalize(inv_(w.normal));
    i.geometric_normal = normalize(inv_(w.geometric_normal));
    i.dpdu = inv_(w.dpdu);
    i.dpdv = inv_(w.dpdv);
    return i;
}

std::optional<ShapeSample> ShapeLight::sample_world(const Point3& ref, Point2 u) const {
    if (!xf_ || similar_) {
        // Solid angles are the same in both frames under a similarity.
        auto s = shape_->sample_toward(prim_, xf_ ? inv_(ref) : ref, u);
        if (s) to_world(&s->isect);
        return s;
    }
    // A general affine map: by area, with the map's area scaling, then to solid angle.
    auto s = shape_->sample_area(prim_, u);
    if (!s) return s;
    double scale = area_scale(*xf_, s->isect.geometric_normal);
    to_world(&s->isect);
    Vector3 d = s->isect.point - ref;
    double d2 = length_squared(d);
    double cos = absdot(s->isect.geometric_normal, d) / std::sqrt(d2);
    if (!(d2 > 0) || cos == 0) return std::nullopt;
    s->pdf = s->pdf / scale * d2 / cos;
    return s;
}

std::optional<LightLiSample> ShapeLight::sample_li(const LightSampleContext& ctx,
                                                   Point2 u) const {
    auto s = sample_world(ctx.p, u);
    if (!s || !(s->pdf > 0)) return std::nullopt;
    Vector3 d = s->isect.point - ctx.p;
    double dist = length(d);
    if (!(dist > 0)) return std::nullopt;
    Vector3 wi = d / dist;
    Color L = material_->emitted(s->isect, -wi);
    if (L.is_black()) return std::nullopt;
    LightLiSample out{L, wi, s->pdf, s->isect.point, dist};
    out.n_light = s->isect.normal;
    out.ng_light = s->isect.geometric_normal;
    return out;
}

double ShapeLight::pdf_li(const LightSampleContext& ctx, const Vector3& wi,
                          const IsectPoint* on_light) const {
    if (!on_light) return 0;
    if (!xf_) return shape_->pdf_toward(prim_, ctx.p, wi, *on_light);
    IsectPoint local = to_shape_frame(*on_light);
    if (similar_)
        return shape_->pdf_toward(prim_, inv_(ctx.p), normalize(inv_(wi)), local);
    double pa = shape_->pdf_area(prim_, local);
    double scale = area_scale(*xf_, local.geometric_normal);
    double d2 = length_squared(on_light->point - ctx.p);
    double cos = absdot(on_light->geometric_normal, wi);
    return cos > 0 ? pa / scale * d2 / cos : 0;
}

Color ShapeLight::L(const IsectPoint& on_light, const Vector3& w) const {
    return material_->emitted(on_light, w);
}

Color ShapeLight::power() const {
    return material_->emission->average() *
           (kPi * (material_->two_sided ? 2 : 1) * area_);
}

std::optional<LightBounds> ShapeLight::bounds() const {
    LightBounds b;
    Bounds3 box = shape_->bounds(prim_);
    b.bounds = xf_ ? (*xf_)(box) : box;
    b.phi = power().average();
    b.two_sided = material_->two_sided;
    b.cos_theta_e = 0;  // emission over the hemisphere of each normal
    b.cos_theta_o = -1;
    if (shape_->flat()) {
        // The cone of the shading normals at the corners and the centre.
        Vector3 sum;
        std::vector<Vector3> ns;
        for (Point2 u : {Point2{0, 0}, Point2{1, 0}, Point2{0, 1}, Point2{0.5, 0.5},
                         Point2{kOneMinusEpsilon, kOneMinusEpsilon}}) {
            auto s = shape_->sample_area(prim_, u);
            if (!s) continue;
            to_world(&s->isect);
            ns.push_back(Vector3(s->isect.normal));
            sum += ns.back();
        }
        if (!ns.empty() && length_squared(sum) > 0) {
            b.w = normalize(sum);
            double c = 1;
            for (const Vector3& n : ns) c = std::min(c, dot(n, b.w));
            b.cos_theta_o = std::max(-1.0, c - 1e-6);
        }
    }
    return b;
}

// --- environment ---

EnvironmentLight::EnvironmentLight(const Color& scale, std::shared_ptr<const Image> image,
                                   const Transform& world_from_map, EnvMapping mapping)
    : Light(LightType::kInfinite),
      scale_(scale),
      image_(std::move(image)),
      world_from_map_(world_from_map),
      mapping_(mapping) {
    if (!image_ || image_->width == 0 || image_->height == 0) {
        image_.reset();
        return;
    }
    int w = image_->width, h = image_->height;
    std::vector<Real> f(size_t(w) * h);
    if (mapping_ == EnvMapping::kEqualArea) {
        // Nearest-texel lookups over texels of equal solid angle: each texel's weight
        // is its value.
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                f[size_t(y) * w + x] = std::max(0.0, image_->at(x, y).average());
    } else {
        // The largest channel mean over the pixel and its neighbours (so the bilinear
        // lookup is never non-zero where the density is zero), times sin(theta).
        for (int y = 0; y < h; ++y) {
            double sin_t = std::sin(kPi * (y + 0.5) / h);
            for (int x = 0; x < w; ++x) {
                double m = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        int yy = std::clamp(y + dy, 0, h - 1),
                            xx = ((x + dx) % w + w) % w;
                        m = std::max(m, image_->at(xx, yy).average());
                    }
                f[size_t(y) * w + x] = m * sin_t;
            }
        }
    }
    dist_ = std::make_unique<Distribution2D>(f, w, h);
}

EnvironmentLight::~EnvironmentLight() = default;

Vector3 EnvironmentLight::to_local(const Vector3& w) const {
    return normalize(world_from_map_.inverse()(w));
}

Vector3 EnvironmentLight::to_world(const Vector3& w) const {
    return normalize(world_from_map_(w));
}

Point2 EnvironmentLight::map_uv(const Vector3& d) const {
    if (mapping_ == EnvMapping::kEqualArea) return equal_area_sphere_to_square(d);
    double theta = std::acos(std::clamp(d.y, -1.0, 1.0));
    double phi = std::atan2(d.x, -d.z);  // 0 toward -z, pi/2 toward +x
    return {0.5 + phi / (2 * kPi), theta / kPi};
}

Color EnvironmentLight::lookup(const Point2& uv) const {
    const Image& im = *image_;
    if (mapping_ == EnvMapping::kEqualArea) {
        int x = std::clamp(static_cast<int>(uv.x * im.width), 0, im.width - 1);
        int y = std::clamp(static_cast<int>(uv.y * im.height), 0, im.height - 1);
        const Color& c = im.at(x, y);  // negative texels emit nothing
        return {std::max(0.0, c.r), std::max(0.0, c.g), std::max(0.0, c.b)};
    }
    // Bilinear, wrapping in u, clamped in v; texel centres at (i + 0.5) / size.
    double x = uv.x * im.width - 0.5, y = uv.y * im.height - 0.5;
    double fx = std::floor(x), fy = std::floor(y);
    double ax = x - fx, ay = y - fy;
    int x0 = ((static_cast<int>(fx) % im.width) + im.width) % im.width;
    int x1 = (x0 + 1) % im.width;
    int y0 = std::clamp(static_cast<int>(fy), 0, im.height - 1);
    int y1 = std::clamp(static_cast<int>(fy) + 1, 0, im.height - 1);
    return (im.at(x0, y0) * (1 - ax) + im.at(x1, y0) * ax) * (1 - ay) +
           (im.at(x0, y1) * (1 - ax) + im.at(x1, y1) * ax) * ay;
}

Color EnvironmentLight::radiance(const Vector3& dir) const {
    if (!image_) return scale_;
    return lookup(map_uv(to_local(dir))) * scale_;
}

Color EnvironmentLight::Le(const Ray& ray) const { return radiance(ray.direction); }

std::optional<LightLiSample> EnvironmentLight::sample_li(const LightSampleContext& ctx,
                                                         Point2 u) const {
    Vector3 wi;
    double pdf;
    if (!dist_) {
        wi = sample_uniform_sphere(u);
        pdf = kInv4Pi;
    } else {
        double pdf_uv;
        Point2 uv = dist_->sample(u, &pdf_uv);
        if (!(pdf_uv > 0)) return std::nullopt;
        if (mapping_ == EnvMapping::kEqualArea) {
            wi = to_world(equal_area_square_to_sphere(uv));
            pdf = pdf_uv * kInv4Pi;  // the map's Jacobian is 4 pi everywhere
        } else {
            double theta = uv.y * kPi, phi = (uv.x - 0.5) * 2 * kPi;
            double st = std::sin(theta);
            if (!(st > 0)) return std::nullopt;
            wi = to_world({st * std::sin(phi), std::cos(theta), -st * std::cos(phi)});
            pdf = pdf_uv / (2 * kPi * kPi * st);
        }
    }
    return LightLiSample{radiance(wi), wi, pdf, ctx.p + wi * (2 * radius_), kInfinity};
}

double EnvironmentLight::pdf_li(const LightSampleContext&, const Vector3& wi,
                                const IsectPoint*) const {
    if (!dist_) return kInv4Pi;
    Vector3 d = to_local(wi);
    Point2 uv = map_uv(d);
    if (mapping_ == EnvMapping::kEqualArea) return dist_->pdf(uv) * kInv4Pi;
    double st = std::sqrt(std::max(0.0, 1 - d.y * d.y));
    if (!(st > 0)) return 0;
    return dist_->pdf(uv) / (2 * kPi * kPi * st);
}

Color EnvironmentLight::power() const {
    // 4 pi^2 r^2 times the mean radiance over the sphere.
    Color mean = scale_;
    if (image_) {
        Color sum;
        double wsum = 0;
        for (int y = 0; y < image_->height; ++y) {
            double st = 1;
            if (mapping_ == EnvMapping::kEquirect) {
                st = std::sin(kPi * (y + 0.5) / image_->height);
                for (int x = 0; x < image_->width; ++x) sum += image_->at(x, y) * st;
            } else {
                for (int x = 0; x < image_->width; ++x)
                    sum +=
                        lookup({(x + 0.5) / image_->width, (y + 0.5) / image_->height});
            }
            wsum += st * image_->width;
        }
        mean = wsum > 0 ? sum / wsum * scale_ : Color(0);
    }
    return mean * (4 * kPi * kPi * radius_ * radius_);
}

void EnvironmentLight::preprocess(const Bounds3& b) {
    if (!b.empty() && b.is_finite()) {
        center_ = b.centroid();
        radius_ = std::max(1e-9, length(b.diagonal()) / 2);
    }
}

// --- rays leaving lights (paths traced from the lights) ---

namespace {

// A point on the disk of radius r through `center` perpendicular to d, and the ray from
// it along d started r behind the disk (directional and environment light).
Ray ray_from_disk(const Point3& center, double r, const Vector3& d, Point2 u) {
    Frame f = Frame::from_z(d);
    Point2 c = sample_disk_concentric(u);
    Point3 p = center + (f.x * c.x + f.y * c.y) * r;
    return Ray(p - d * r, d);
}

}  // namespace

std::optional<LightLeSample> PointLight::sample_le(Point2 u1, Point2, double time) const {
    LightLeSample s;
    s.ray = Ray(p_, sample_uniform_sphere(u1));
    s.ray.time = time;
    s.L = e_;
    s.pdf_pos = 1;
    s.pdf_dir = kInv4Pi;
    return s;
}

void PointLight::pdf_le(const Point3&, const Vector3&, const IsectPoint*, double* pdf_pos,
                        double* pdf_dir) const {
    *pdf_pos = 0;
    *pdf_dir = kInv4Pi;
}

std::optional<LightLeSample> SpotLight::sample_le(Point2 u1, Point2, double time) const {
    Frame f = Frame::from_z(axis_);
    Vector3 w = f.from_local(sample_uniform_cone(u1, cos_angle_));
    LightLeSample s;
    s.ray = Ray(p_, w);
    s.ray.time = time;
    s.L = e_ * profile(dot(w, axis_));
    s.pdf_pos = 1;
    s.pdf_dir = uniform_cone_pdf(cos_angle_);
    if (s.L.is_black()) return std::nullopt;
    return s;
}

void SpotLight::pdf_le(const Point3&, const Vector3& w, const IsectPoint*,
                       double* pdf_pos, double* pdf_dir) const {
    *pdf_pos = 0;
    *pdf_dir = dot(w, axis_) >= cos_angle_ ? uniform_cone_pdf(cos_angle_) : 0;
}

std::optional<LightLeSample> DirectionalLight::sample_le(Point2 u1, Point2,
                                                         double time) const {
    LightLeSample s;
    s.ray = ray_from_disk(center_, scene_radius_, -to_light_, u1);
    s.ray.time = time;
    s.L = e_;
    s.pdf_pos = 1 / (kPi * scene_radius_ * scene_radius_);
    s.pdf_dir = 1;
    return s;
}

void DirectionalLight::pdf_le(const Point3&, const Vector3&, const IsectPoint*,
                              double* pdf_pos, double* pdf_dir) const {
    *pdf_pos = 1 / (kPi * scene_radius_ * scene_radius_);
    *pdf_dir = 0;
}

std::optional<LightLeSample> ShapeLight::sample_le(Point2 u1, Point2 u2,
                                                   double time) const {
    auto a = shape_->sample_area(prim_, u1);
    if (!a || !(a->pdf > 0)) return std::nullopt;
    double scale = xf_ ? area_scale(*xf_, a->isect.geometric_normal) : 1;
    to_world(&a->isect);
    const IsectPoint& p = a->isect;
    // Cosine-weighted about the emitting (shading) normal; both sides when two-sided.
    Vector3 n(p.normal);
    double side_pdf = 1;
    if (material_->two_sided) {
        side_pdf = 0.5;
        if (u2.x < 0.5) {
            u2.x *= 2;
        } else {
            u2.x = (u2.x - 0.5) * 2;
            n = -n;
        }
        u2.x = std::min(u2.x, 0x1.fffffffffffffp-1);
    }
    Vector3 local = sample_cosine_hemisphere(u2);
    Vector3 w = Frame::from_z(n).from_local(local);
    LightLeSample s;
    s.L = material_->emitted(p, w);
    if (s.L.is_black() || !(local.z > 0)) return std::nullopt;
    // Off the surface to the side the ray leaves, as the integrators spawn rays.
    Normal3 side = face_forward(p.geometric_normal, w);
    s.ray = Ray(p.point + Vector3(side) * p.error, w);
    s.ray.origin_shape = p.shape;
    s.ray.origin_prim = p.prim;
    s.ray.time = time;
    s.pdf_pos = a->pdf / scale;
    s.pdf_dir = cosine_hemisphere_pdf(local.z) * side_pdf;
    s.n = p.normal;
    s.ng = p.geometric_normal;
    return s;
}

void ShapeLight::pdf_le(const Point3&, const Vector3& w, const IsectPoint* on_light,
                        double* pdf_pos, double* pdf_dir) const {
    *pdf_pos = *pdf_dir = 0;
    if (!on_light) return;
    IsectPoint local = to_shape_frame(*on_light);
    double scale = xf_ ? area_scale(*xf_, local.geometric_normal) : 1;
    *pdf_pos = shape_->pdf_area(prim_, local) / scale;
    double c = dot(w, on_light->normal);
    if (material_->two_sided)
        *pdf_dir = std::abs(c) * kInvPi * 0.5;
    else
        *pdf_dir = std::max(0.0, c) * kInvPi;
}

std::optional<LightLeSample> EnvironmentLight::sample_le(Point2 u1, Point2 u2,
                                                         double time) const {
    // The direction toward the light as sample_li draws it, then a ray from the disk
    // across the scene's bounding sphere travelling the other way.
    LightSampleContext ctx{center_, Normal3(0, 0, 0)};
    auto li = sample_li(ctx, u1);
    if (!li || !(li->pdf > 0)) return std::nullopt;
    LightLeSample s;
    s.ray = ray_from_disk(center_, radius_, -li->wi, u2);
    s.ray.time = time;
    s.L = li->L;
    s.pdf_pos = 1 / (kPi * radius_ * radius_);
    s.pdf_dir = li->pdf;
    return s;
}

void EnvironmentLight::pdf_le(const Point3&, const Vector3& w, const IsectPoint*,
                              double* pdf_pos, double* pdf_dir) const {
    *pdf_pos = 1 / (kPi * radius_ * radius_);
    *pdf_dir = pdf_li(LightSampleContext{center_, Normal3(0, 0, 0)}, -w, nullptr);
}

}  // namespace snell
