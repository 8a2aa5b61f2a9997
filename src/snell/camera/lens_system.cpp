#include "snell/camera/lens_system.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "snell/sampling/warp.h"
#include "snell/shading/fresnel.h"
#include "snell/util/float_file.h"

namespace snell {

namespace {

// Base-2 and base-3 radical inverses of i: well-spread points over the rear element.
double radical_inverse(int base, uint32_t i) {
    double inv = 1.0 / base, f = inv, r = 0;
    for (; i > 0; i /= base, f *= inv) r += f * (i % base);
    return r;
}

// Where ray (in pbrt-v4's lens space, the scene toward -z) meets the sphere of `radius`
// centred on the axis at z_centre: the crossing on the element's side of the sphere
// (the nearer one where the ray runs toward the sphere's centre's side), its normal
// facing the ray. pbrt-v4's IntersectSphericalElement.
bool hit_element(double radius, double z_centre, const Ray& ray, double* t, Normal3* n) {
    Vector3 o = ray.origin - Point3(0, 0, z_centre);
    const Vector3& d = ray.direction;
    double a = dot(d, d), b = 2 * dot(d, o), c = dot(o, o) - radius * radius;
    double disc = b * b - 4 * a * c;
    if (!(disc >= 0) || !(a > 0)) return false;
    double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    double t0 = q / a, t1 = q != 0 ? c / q : t0;
    if (t0 > t1) std::swap(t0, t1);
    bool closer = (d.z > 0) != (radius < 0);
    *t = closer ? t0 : t1;
    if (!(*t >= 0)) return false;
    Vector3 m = normalize(o + d * *t);
    if (dot(m, d) > 0) m = -m;  // facing the ray
    *n = Normal3(m.x, m.y, m.z);
    return true;
}

// Refracts the ray's direction at normal n from index eta_i into eta_t (air: 0 or 1).
bool bend(Ray* ray, const Normal3& n, double eta_i, double eta_t) {
    std::optional<Vector3> w = refract(normalize(ray->direction), n,
                                       eta_i > 0 ? eta_i : 1, eta_t > 0 ? eta_t : 1);
    if (!w) return false;
    ray->direction = *w;
    return true;
}

// Where ray l (in lens space) meets interface e, whose vertex is at z on the axis: the
// point and, for a sphere, its normal facing the ray; false if it misses.
bool meet(const LensInterface& e, double z, const Ray& l, Point3* p, Normal3* n) {
    double t;
    if (e.radius == 0) {  // the stop's plane
        t = (z - l.origin.z) / l.direction.z;
        if (!(t >= 0)) return false;
    } else if (!hit_element(e.radius, z + e.radius, l, &t, n)) {
        return false;
    }
    *p = l.at(t);
    return true;
}

Ray flip_z(const Ray& r) {
    Ray out = r;
    out.origin.z = -r.origin.z;
    out.direction.z = -r.direction.z;
    return out;
}

constexpr size_t kMaxInterfaces = 64;
constexpr int kPupilRings = 64;  // exit pupil bounds across half the diagonal
// Rear-element points tried for each ring: 2^17 over a square 3 rear radii wide, about
// 1/360 of its width apart (pbrt-v4 tries 2^20, 1/1024 apart, at eight times the cost; a
// pupil thinner than the spacing, a sliver at the film's corners, could be missed, and
// that ring would then see nothing).
constexpr uint32_t kPupilSamples = 1 << 17;

}  // namespace

double LensSystem::front_z() const {
    double z = 0;
    for (const LensInterface& e : elements_) z += e.thickness;
    return z;
}

double ApertureMask::at(double x, double y) const {
    double fx = (x + 1) / 2 * width - 0.5, fy = (y + 1) / 2 * height - 0.5;
    if (!(fx > -1 && fx < width && fy > -1 && fy < height)) return 0;  // or NaN
    int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    double ax = fx - x0, ay = fy - y0;
    auto v = [&](int i, int j) {
        return i < 0 || j < 0 || i >= width || j >= height
                   ? 0.0
                   : double(values[size_t(j) * width + i]);
    };
    return (v(x0, y0) * (1 - ax) + v(x0 + 1, y0) * ax) * (1 - ay) +
           (v(x0, y0 + 1) * (1 - ax) + v(x0 + 1, y0 + 1) * ax) * ay;
}

namespace {

// Scaled to a mean of pi / 4, the round stop's share of its square.
ApertureMask normalized(ApertureMask m) {
    double sum = 0;
    for (float v : m.values) sum += v;
    if (!(sum > 0)) return {};
    double k = kPi / 4 / (sum / double(m.values.size()));
    for (float& v : m.values) v = float(v * k);
    return m;
}

// 1 inside the polygon (by its winding number), 0 outside, at each texel's centre; row r
// holds y = -(-1 + 2 (r + 1/2) / res): pbrt-v4 draws its built-in shapes with y up and
// then flips the image, as it does image files, which are drawn top down.
ApertureMask polygon(const std::vector<Point2>& vert, int res) {
    ApertureMask m{res, res, std::vector<float>(size_t(res) * res)};
    for (int y = 0; y < res; ++y)
        for (int x = 0; x < res; ++x) {
            Point2 p{-1 + 2 * (x + 0.5) / res, -1 + 2 * (y + 0.5) / res};
            int winding = 0;
            for (size_t i = 0; i < vert.size(); ++i) {
                const Point2 &a = vert[i], &b = vert[(i + 1) % vert.size()];
                double e = (p.x - a.x) * (b.y - a.y) - (p.y - a.y) * (b.x - a.x);
                if (a.y <= p.y) {
                    if (b.y > p.y && e > 0) ++winding;
                } else if (b.y <= p.y && e < 0) {
                    --winding;
                }
            }
            m.values[size_t(res - 1 - y) * res + x] = winding != 0 ? 1.0f : 0.0f;
        }
    return m;
}

}  // namespace

ApertureMask ApertureMask::builtin(const std::string& name) {
    const int res = 256;  // pbrt-v4's
    if (name == "gaussian") {
        ApertureMask m{res, res, std::vector<float>(size_t(res) * res)};
        for (int y = 0; y < res; ++y)
            for (int x = 0; x < res; ++x) {
                double u = -1 + 2 * (x + 0.5) / res, v = -1 + 2 * (y + 0.5) / res;
                m.values[size_t(y) * res + x] =
                    float(std::max(0.0, std::exp(-(u * u + v * v)) - std::exp(-1.0)));
            }
        return normalized(std::move(m));
    }
    if (name == "square") {
        ApertureMask m{res, res, std::vector<float>(size_t(res) * res)};
        for (int y = res / 4; y < 3 * res / 4; ++y)
            for (int x = res / 4; x < 3 * res / 4; ++x) m.values[size_t(y) * res + x] = 1;
        return normalized(std::move(m));
    }
    if (name == "pentagon") {
        // A regular pentagon, a vertex up, scaled by 0.8 (pbrt-v4's).
        const double c1 = (std::sqrt(5.0) - 1) / 4, c2 = (std::sqrt(5.0) + 1) / 4;
        const double s1 = std::sqrt(10 + 2 * std::sqrt(5.0)) / 4,
                     s2 = std::sqrt(10 - 2 * std::sqrt(5.0)) / 4;
        std::vector<Point2> v = {{0, 1}, {s1, c1}, {s2, -c2}, {-s2, -c2}, {-s1, c1}};
        for (Point2& p : v) p = {0.8 * p.x, 0.8 * p.y};
        return normalized(polygon(v, res));
    }
    if (name == "star") {
        // Five points: outer radius 1, inner cos 72 / cos 36.
        std::vector<Point2> v(10);
        for (int i = 0; i < 10; ++i) {
            double r = (i & 1) ? 1.0 : std::cos(radians(72.0)) / std::cos(radians(36.0));
            v[9 - i] = {r * std::cos(kPi * i / 5), r * std::sin(kPi * i / 5)};
        }
        return normalized(polygon(v, res));
    }
    return {};
}

ApertureMask ApertureMask::from_image(int width, int height,
                                      std::vector<float> top_down) {
    ApertureMask m{width, height, std::vector<float>(top_down.size())};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            m.values[size_t(height - 1 - y) * width + x] =
                std::max(0.0f, top_down[size_t(y) * width + x]);
    return normalized(std::move(m));
}

bool LensSystem::trace_from_film(const Ray& r, Ray* out, double* weight) const {
    if (weight) *weight = 1;
    double z = 0;
    Ray l = flip_z(r);
    for (int i = int(elements_.size()) - 1; i >= 0; --i) {
        const LensInterface& e = elements_[i];
        z -= e.thickness;
        Point3 p;
        Normal3 n;
        const bool stop = e.radius == 0;
        if (!meet(e, z, l, &p, &n)) return false;
        if (stop && !aperture_.empty()) {
            // The stop's shape, over the square of its radius.
            double w = aperture_.at(p.x / e.aperture_radius, p.y / e.aperture_radius);
            if (!(w > 0)) return false;
            if (weight) *weight = w;
        } else if (sqr(p.x) + sqr(p.y) > sqr(e.aperture_radius)) {
            return false;
        }
        l.origin = p;
        if (!stop && !bend(&l, n, e.eta, i > 0 ? elements_[i - 1].eta : 1)) return false;
    }
    if (out) *out = flip_z(l);
    return true;
}

bool LensSystem::trace_from_scene(const Ray& r, Ray* out) const {
    double z = -front_z();
    Ray l = flip_z(r);
    for (size_t i = 0; i < elements_.size(); ++i) {
        const LensInterface& e = elements_[i];
        Point3 p;
        Normal3 n;
        const bool stop = e.radius == 0;
        if (!meet(e, z, l, &p, &n)) return false;
        if (sqr(p.x) + sqr(p.y) > sqr(e.aperture_radius)) return false;
        l.origin = p;
        if (!stop && !bend(&l, n, i > 0 ? elements_[i - 1].eta : 1, e.eta)) return false;
        z += e.thickness;
    }
    if (out) *out = flip_z(l);
    return true;
}

// A ray parallel to the axis at a small height, traced through the lens each way: where
// it crosses the axis is a focal point, where its extension meets the incoming ray's
// height a principal plane (pbrt-v4's ComputeThickLensApproximation; z as pbrt-v4's
// lens space has it, negative toward the scene). [0]: the film side, [1]: the scene's.
bool LensSystem::thick_lens(double pz[2], double fz[2]) const {
    const double x = 0.001 * diagonal_;
    auto cardinal = [](const Ray& in, const Ray& out, double* p, double* f) {
        if (!(std::abs(out.direction.x) > 0)) return false;
        double tf = -out.origin.x / out.direction.x;
        *f = -out.at(tf).z;
        double tp = (in.origin.x - out.origin.x) / out.direction.x;
        *p = -out.at(tp).z;
        return std::isfinite(*f) && std::isfinite(*p);
    };
    Ray scene(Point3(x, 0, front_z() + 1), Vector3(0, 0, -1)), film;
    if (!trace_from_scene(scene, &film) || !cardinal(scene, film, &pz[0], &fz[0]))
        return false;
    film = Ray(Point3(x, 0, rear_z() - 1), Vector3(0, 0, 1));
    return trace_from_film(film, &scene) && cardinal(film, scene, &pz[1], &fz[1]);
}

LensSystem::Box LensSystem::bound_exit_pupil(double r0, double r1) const {
    const double rear = elements_.back().aperture_radius;
    const double lo = -1.5 * rear, hi = 1.5 * rear;
    Box b;
    for (uint32_t i = 0; i < kPupilSamples; ++i) {
        Point3 film(r0 + (r1 - r0) * (i + 0.5) / kPupilSamples, 0, 0);
        double px = lo + (hi - lo) * radical_inverse(2, i),
               py = lo + (hi - lo) * radical_inverse(3, i);
        bool inside = !b.empty() && px >= b.x0 && px <= b.x1 && py >= b.y0 && py <= b.y1;
        if (inside) continue;
        if (!trace_from_film(Ray(film, Point3(px, py, rear_z()) - film), nullptr))
            continue;
        if (b.empty()) {
            b = {px, py, px, py};
        } else {
            b.x0 = std::min(b.x0, px), b.x1 = std::max(b.x1, px);
            b.y0 = std::min(b.y0, py), b.y1 = std::max(b.y1, py);
        }
    }
    if (b.empty()) return b;
    // Widened by twice the samples' spacing, so that the box holds the whole pupil.
    const double pad = 2 * std::sqrt(2.0) * (hi - lo) / std::sqrt(double(kPupilSamples));
    return {b.x0 - pad, b.y0 - pad, b.x1 + pad, b.y1 + pad};
}

LensSystem LensSystem::make(const std::vector<double>& rows, double stop_diameter_mm,
                            double film_diagonal_mm, double focus_distance,
                            std::string* why, bool* clamped, ApertureMask aperture) {
    LensSystem s;
    s.aperture_ = std::move(aperture);
    *why = "";
    if (clamped) *clamped = false;
    if (rows.empty() || rows.size() % 4 != 0) {
        *why =
            "a lens prescription takes rows of 4 numbers (radius, thickness, index, "
            "aperture diameter), found " +
            std::to_string(rows.size()) + " numbers";
        return s;
    }
    // Real lenses have a few dozen interfaces; the bound keeps the exit-pupil search
    // (64 rings of 2^17 rays through every interface) to a fraction of a second.
    if (rows.size() > 4 * kMaxInterfaces) {
        *why = "a lens of " + std::to_string(rows.size() / 4) +
               " interfaces (snell reads " + std::to_string(kMaxInterfaces) + " at most)";
        return s;
    }
    for (double v : rows)
        if (!std::isfinite(v)) {
            *why = "the lens prescription holds a number that is not finite";
            return s;
        }
    if (!(film_diagonal_mm > 0) || !std::isfinite(film_diagonal_mm)) {
        *why = "the film's diagonal must be above 0";
        return s;
    }
    if (!(focus_distance > 0) || !std::isfinite(focus_distance)) {
        *why = "the focus distance must be above 0";
        return s;
    }
    s.diagonal_ = film_diagonal_mm / 1000;
    for (size_t i = 0; i < rows.size(); i += 4) {
        LensInterface e{rows[i] / 1000, rows[i + 1] / 1000, rows[i + 2],
                        rows[i + 3] / 2000};
        const std::string row = "lens row " + std::to_string(i / 4 + 1);
        if (e.thickness < 0 || e.eta < 0 || !(e.aperture_radius > 0)) {
            *why = row +
                   ": the thickness and index must not be negative and the "
                   "aperture must be above 0";
            return s;
        }
        if (e.radius == 0) {
            if (!(stop_diameter_mm > 0)) {
                *why = "the aperture stop's diameter must be above 0";
                return s;
            }
            if (stop_diameter_mm / 2000 > e.aperture_radius) {
                if (clamped) *clamped = true;
            } else {
                e.aperture_radius = stop_diameter_mm / 2000;
            }
        } else if (std::abs(e.radius) < e.aperture_radius) {
            *why = row + ": its aperture is wider than its sphere";
            return s;
        }
        s.elements_.push_back(e);
    }
    double pz[2], fz[2];
    if (!s.thick_lens(pz, fz)) {
        *why =
            "no ray near the axis passes the lens both ways (is the stop very "
            "small, or the prescription not a lens?)";
        return s;
    }
    // Moving the lens by delta focuses it at focus_distance (pbrt-v4's FocusThickLens:
    // the thick lens's imaging equation solved for the film's distance).
    s.focal_ = fz[0] - pz[0];
    const double z = -focus_distance;
    const double c = (pz[1] - z - pz[0]) * (pz[1] - z - 4 * s.focal_ - pz[0]);
    if (!(c > 0) || !(s.focal_ > 0)) {
        *why = "the lens cannot focus at " + std::to_string(focus_distance) +
               " (nearer than it can focus, or it does not converge light)";
        return s;
    }
    const double delta = (pz[1] - z + pz[0] - std::sqrt(c)) / 2;
    s.elements_.back().thickness += delta;
    if (!(s.elements_.back().thickness > 0)) {
        *why = "focused at " + std::to_string(focus_distance) +
               ", the lens would sit behind the film";
        return s;
    }
    // Each ring's bound is its own: any split over threads gives the same bounds.
    s.pupils_.resize(kPupilRings);
    tbb::parallel_for(0, kPupilRings, [&](int i) {
        double half = s.diagonal_ / 2;
        s.pupils_[i] =
            s.bound_exit_pupil(half * i / kPupilRings, half * (i + 1) / kPupilRings);
    });
    return s;
}

double LensSystem::sample(double x, double y, Point2 u, Ray* out) const {
    const double r = std::hypot(x, y);
    int ring = static_cast<int>(r / (diagonal_ / 2) * kPupilRings);
    const Box& b = pupils_[std::clamp(ring, 0, kPupilRings - 1)];
    if (b.empty()) return 0;
    // A point of the pupil's box, turned from +x to the film point's side of the axis.
    double lx = b.x0 + (b.x1 - b.x0) * u.x, ly = b.y0 + (b.y1 - b.y0) * u.y;
    double area = (b.x1 - b.x0) * (b.y1 - b.y0);
    double sin = r > 0 ? y / r : 0, cos = r > 0 ? x / r : 1;
    Point3 film(x, y, 0);
    Point3 pupil(cos * lx - sin * ly, sin * lx + cos * ly, rear_z());
    Ray from_film(film, pupil - film);
    double stop;
    if (!trace_from_film(from_film, out, &stop)) return 0;
    out->direction = normalize(out->direction);
    double c = normalize(from_film.direction).z;
    return stop * sqr(sqr(c)) * area / sqr(rear_z());
}

std::string read_lens_file(const std::string& path, std::vector<double>* numbers) {
    // One row past the limit, so that make() names the lens's length.
    int line;
    std::string why = read_float_file(path, 4 * (kMaxInterfaces + 1), numbers, &line);
    return why.empty() || line == 0 ? why : "line " + std::to_string(line) + ": " + why;
}

}  // namespace snell
