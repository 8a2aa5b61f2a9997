#include "snell/integrators/bdpt.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "snell/lights/light.h"
#include "snell/scene/input_error.h"

namespace snell {

// One vertex of a subpath (pbrt-v3's Vertex): the camera, a light, or a surface. A light
// vertex "at infinity" (an environment, a directional light, or where a camera path
// escaped) keeps the direction from the scene toward it instead of a point.
struct BdptIntegrator::PathVertex {
    enum class Kind : uint8_t { kCamera, kLight, kSurface } kind = Kind::kSurface;
    bool delta = false;     // scattered by a specular lobe
    bool infinite = false;  // a light vertex at infinity
    Color beta;
    double pdf_fwd = 0, pdf_rev = 0;  // area densities (solid angle toward infinity)
    Point3 p;
    Normal3 ng{0, 0, 0}, ns{0, 0, 0};  // zero off surfaces (points, infinity)
    Vector3 toward;  // infinite vertices: unit, from the scene toward the light
    // The light of a light vertex, or the emitter a surface vertex lies on (null for a
    // surface that does not emit, and for an escaped camera path: every environment).
    const Light* light = nullptr;
    Vertex sv;   // a surface vertex's hit and BSDF
    Vector3 wo;  // surface: unit, toward the previous vertex of its own subpath
    double time = 0;

    bool on_surface() const { return ng.x != 0 || ng.y != 0 || ng.z != 0; }
    bool is_light() const {
        return kind == Kind::kLight || (kind == Kind::kSurface && light != nullptr);
    }
    bool is_delta_light() const {
        return kind == Kind::kLight && light && light->is_delta();
    }
    bool connectible() const {
        switch (kind) {
            case Kind::kCamera:
                return true;
            case Kind::kLight:
                return !infinite ||
                       (light && light->type() != LightType::kDeltaDirection);
            default:
                return sv.bsdf.has_non_specular();
        }
    }
    // The unit direction from this vertex to `next` (to its light, for infinity).
    bool direction_to(const PathVertex& next, Vector3* w, double* dist2) const {
        if (next.infinite) {
            *w = next.toward;
            *dist2 = 1;
            return true;
        }
        if (infinite) {
            *w = -toward;
            *dist2 = 1;
            return true;
        }
        Vector3 d = next.p - p;
        *dist2 = length_squared(d);
        if (!(*dist2 > 0)) return false;
        *w = d / std::sqrt(*dist2);
        return true;
    }
    // pbrt-v3's ConvertDensity: a solid-angle density at this vertex toward `next` as an
    // area density at next.
    double convert_density(double pdf, const PathVertex& next) const {
        if (next.infinite) return pdf;
        Vector3 w;
        double d2;
        if (!direction_to(next, &w, &d2)) return 0;
        if (next.on_surface()) pdf *= absdot(next.ng, w);
        return pdf / d2;
    }
};

namespace {

using PV = BdptIntegrator::PathVertex;

// pbrt-v3's CorrectShadingNormal at vertex v, for importance.
double shading_correction(const PV& v, const Vector3& wo, const Vector3& wi,
                          TransportMode mode) {
    if (mode != TransportMode::kImportance) return 1;
    return importance_shading_factor(wo, wi, Vector3(v.ns), v.ng);
}

// The BSDF of surface vertex v toward `next` (pbrt-v3's Vertex::f).
Color vertex_f(const PV& v, const PV& next, TransportMode mode) {
    Vector3 wi;
    double d2;
    if (!v.direction_to(next, &wi, &d2)) return {};
    return v.sv.bsdf.f(v.wo, wi, mode) * shading_correction(v, v.wo, wi, mode);
}

// Temporary changes of vertices for the MIS weight, undone when it goes out of scope
// (pbrt-v3's ScopedAssignment).
template <class T>
struct Scoped {
    T* target = nullptr;
    T saved{};
    Scoped() = default;
    Scoped(T* t, T value) : target(t) {
        if (target) saved = *target, *target = value;
    }
    Scoped(const Scoped&) = delete;
    Scoped& operator=(Scoped&& o) {
        if (target) *target = saved;
        target = o.target, saved = o.saved, o.target = nullptr;
        return *this;
    }
    ~Scoped() {
        if (target) *target = saved;
    }
};

double remap0(double f) { return f != 0 ? f : 1; }

}  // namespace

BdptIntegrator::BdptIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                               std::unique_ptr<Filter> filter)
    : TransportIntegrator(scene, std::move(sampler), std::move(filter)),
      lights_(make_light_sampler("power", scene.transport_lights())),
      max_depth_(scene.options.max_depth + 1) {
    if (std::string why = scene.camera().importance_problem(); !why.empty())
        throw InputError("snell: error: the bdpt integrator cannot trace light toward " +
                         why + " yet; use a perspective camera or the path integrator");
}

void BdptIntegrator::render(uint64_t first, uint64_t end, Film* film,
                            std::atomic<uint64_t>* done,
                            std::vector<ThreadStats>* stats) {
    // Under a tile queue (MPI) the splats collect in this process's film, whichever
    // pixels they reach; render/distributed.cpp sends them to rank 0 at the end.
    film->enable_splats();
    film_ = film;
    TileIntegrator::render(first, end, film, done, stats);
    film_ = nullptr;
}

// --- subpaths ---

int BdptIntegrator::random_walk(Ray ray, Sampler& sampler, RayCounts& counts, Color beta,
                                double pdf_dir, int max_vertices, TransportMode mode,
                                PathVertex* path, SampledWavelengths* lambda) const {
    if (max_vertices == 0) return 0;
    int bounces = 0;
    double pdf_fwd = pdf_dir;
    MediumStack media;
    int passes = 0;  // surfaces without a BSDF crossed in a row
    while (true) {
        ShapeHit hit;
        bool found = scene_.intersect(ray, 0, kInfinity, &hit);
        media.absorb(found ? hit.t : kInfinity, &beta, lambda);
        if (beta.is_black()) break;
        PathVertex& v = path[bounces];
        PathVertex& prev = path[bounces - 1];
        if (!found) {
            if (mode == TransportMode::kRadiance) {
                v = PathVertex{};
                v.kind = PathVertex::Kind::kLight;
                v.infinite = true;
                v.toward = ray.direction;
                v.p = ray.origin;
                v.beta = beta;
                v.pdf_fwd = pdf_fwd;
                v.time = ray.time;
                ++bounces;
            }
            break;
        }
        v.kind = PathVertex::Kind::kSurface;
        v.delta = false;
        v.infinite = false;
        make_vertex(ray, hit, media, &v.sv, lambda);
        if (v.sv.bsdf.empty()) {  // a medium's boundary: straight on
            if (++passes > 64) break;
            cross(v.sv, &media);
            ray = spawn(v.sv.isect, ray.direction, ray.time);
            continue;
        }
        passes = 0;
        v.beta = beta;
        v.p = v.sv.isect.point;
        v.ng = v.sv.isect.geometric_normal;
        v.ns = Normal3(v.sv.bsdf.frame().z);
        v.wo = -ray.direction;
        v.light = v.sv.isect.material->emissive() ? scene_.area_light(hit) : nullptr;
        v.time = ray.time;
        v.pdf_rev = 0;
        v.pdf_fwd = prev.convert_density(pdf_fwd, v);
        if (++bounces >= max_vertices) break;
        double uc = sampler.get_1d();
        Point2 u = sampler.get_2d();
        auto bs = v.sv.bsdf.sample(v.wo, uc, u, mode);
        if (!bs || !(bs->pdf > 0) || bs->f.is_black()) break;
        pdf_fwd = bs->pdf;
        beta *= bs->f * (absdot(bs->wi, v.ns) / bs->pdf);
        double pdf_rev = v.sv.bsdf.pdf(bs->wi, v.wo, mode);
        if (bs->specular()) {
            v.delta = true;
            pdf_rev = pdf_fwd = 0;
        }
        beta *= shading_correction(v, v.wo, bs->wi, mode);
        ray = continue_path(v.sv, v.wo, bs->wi, ray.time, &media, counts);
        prev.pdf_rev = v.convert_density(pdf_rev, prev);
    }
    return bounces;
}

int BdptIntegrator::camera_subpath(const Ray& ray, Sampler& sampler, RayCounts& counts,
                                   PathVertex* path, AovSample* aov,
                                   SampledWavelengths* lambda) const {
    const Camera& cam = scene_.camera();
    PathVertex& c = path[0];
    c = PathVertex{};
    c.kind = PathVertex::Kind::kCamera;
    c.p = cam.lens_point(ray);  // where the ray left the lens, before near clipping
    c.beta = Color(1);
    c.time = ray.time;
    double pdf_pos, pdf_dir;
    cam.pdf_we(c.p, ray.direction, &pdf_pos, &pdf_dir);
    ++counts.primary;
    int n = random_walk(ray, sampler, counts, Color(1), pdf_dir, max_depth_ + 1,
                        TransportMode::kRadiance, path + 1, lambda) +
            1;
    if (aov && n > 1 && path[1].kind == PathVertex::Kind::kSurface)
        record_aov(path[1].sv, distance(path[1].p, ray.origin), aov);  // as path's
    return n;
}

int BdptIntegrator::light_subpath(double time, Sampler& sampler, RayCounts& counts,
                                  PathVertex* path, SampledWavelengths* lambda) const {
    double ul = sampler.get_1d();
    Point2 u1 = sampler.get_2d(), u2 = sampler.get_2d();
    if (!lights_) return 0;
    auto chosen = lights_->sample(LightSampleContext{}, ul);
    if (!chosen || !(chosen->pmf > 0)) return 0;
    const Light* light = chosen->light;
    auto le = light->sample_le(u1, u2, time);
    if (!le || !(le->pdf_pos > 0) || !(le->pdf_dir > 0) || le->L.is_black()) return 0;
    if (lambda) le->L = light->spectral(le->L, *lambda);
    PathVertex& l = path[0];
    l = PathVertex{};
    l.kind = PathVertex::Kind::kLight;
    l.light = light;
    l.beta = le->L;
    l.p = le->ray.origin;
    l.ng = le->ng;
    l.ns = le->n;
    l.time = time;
    l.infinite = light->type() == LightType::kInfinite ||
                 light->type() == LightType::kDeltaDirection;
    if (l.infinite) l.toward = -le->ray.direction;
    l.pdf_fwd = le->pdf_pos * chosen->pmf;
    double cos = l.on_surface() ? absdot(le->n, le->ray.direction) : 1;
    Color beta = le->L * (cos / (chosen->pmf * le->pdf_pos * le->pdf_dir));
    ++counts.primary;  // rays that start a subpath: from the camera or from a light
    int n = random_walk(le->ray, sampler, counts, beta, le->pdf_dir, max_depth_,
                        TransportMode::kImportance, path + 1, lambda);
    if (l.infinite) {
        // Densities of the infinite light's paths: over the disk at path[1], over
        // directions at the light (pbrt-v3).
        if (n > 0) {
            path[1].pdf_fwd = le->pdf_pos;
            if (path[1].on_surface())
                path[1].pdf_fwd *= absdot(le->ray.direction, path[1].ng);
        }
        l.pdf_fwd = infinite_light_density(-le->ray.direction);
    }
    return n + 1;
}

// --- densities (pbrt-v3's Vertex::Pdf, PdfLight, PdfLightOrigin) ---

double BdptIntegrator::infinite_light_density(const Vector3& toward_light) const {
    double pdf = 0;
    LightSampleContext none{};
    for (const Light* l : scene_.infinite_lights())
        pdf += l->pdf_li(none, toward_light, nullptr) * lights_->pmf(none, l);
    return pdf;
}

double BdptIntegrator::pdf(const PathVertex& v, const PathVertex* prev,
                           const PathVertex& next) const {
    if (v.kind == PathVertex::Kind::kLight) return pdf_light(v, next);
    Vector3 wn;
    double d2;
    if (!v.direction_to(next, &wn, &d2)) return 0;
    double p = 0;
    if (v.kind == PathVertex::Kind::kCamera) {
        double pos;
        scene_.camera().pdf_we(v.p, wn, &pos, &p);
    } else {
        Vector3 wp;
        if (!prev || !v.direction_to(*prev, &wp, &d2)) return 0;
        p = v.sv.bsdf.pdf(wp, wn);
    }
    return v.convert_density(p, next);
}

namespace {

// The densities of v's light emitting along w: from the surface point itself for an
// emitter a path hit, from the point and normals a light sample gave otherwise.
void light_pdf_le(const PV& v, const Vector3& w, double* pos, double* dir) {
    if (v.kind == PV::Kind::kSurface) {
        v.light->pdf_le(v.p, w, &v.sv.isect, pos, dir);
        return;
    }
    IsectPoint at;
    at.point = v.p;
    at.normal = v.ns;
    at.geometric_normal = v.ng;
    v.light->pdf_le(v.p, w, v.on_surface() ? &at : nullptr, pos, dir);
}

}  // namespace

double BdptIntegrator::pdf_light(const PathVertex& v, const PathVertex& next) const {
    Vector3 w;
    double d2;
    if (!v.direction_to(next, &w, &d2)) return 0;
    double p;
    if (v.infinite) {
        // Planar density over the disk across the scene's bounding sphere (the light's
        // own, or an environment's for an escaped camera path).
        const Light* l = v.light;
        if (!l && !scene_.infinite_lights().empty()) l = scene_.infinite_lights().front();
        if (!l) return 0;
        double dir;
        l->pdf_le(v.p, w, nullptr, &p, &dir);
    } else {
        double pos, dir;
        light_pdf_le(v, w, &pos, &dir);
        p = dir / d2;
    }
    if (next.on_surface()) p *= absdot(next.ng, w);
    return p;
}

double BdptIntegrator::pdf_light_origin(const PathVertex& v,
                                        const PathVertex& next) const {
    Vector3 w;
    double d2;
    if (!v.direction_to(next, &w, &d2)) return 0;
    if (v.infinite) return infinite_light_density(-w);
    if (!v.light) return 0;
    double pos, dir;
    light_pdf_le(v, w, &pos, &dir);
    return pos * lights_->pmf(LightSampleContext{}, v.light);
}

Color BdptIntegrator::emitted(const PathVertex& v, const PathVertex& toward,
                              const SampledWavelengths* lambda) const {
    if (v.infinite) {
        Color L;
        Ray r(toward.p, v.toward);
        for (const Light* l : scene_.infinite_lights())
            L += lambda ? l->spectral(l->Le(r), *lambda) : l->Le(r);
        return L;
    }
    Vector3 w;
    double d2;
    if (!v.direction_to(toward, &w, &d2)) return {};
    const Material& m = *v.sv.isect.material;
    Color Le = m.emitted(v.sv.isect, w);
    return lambda ? m.spectral_emission(Le, *lambda) : Le;
}

// --- connections ---

bool BdptIntegrator::visible(const PathVertex& a, const PathVertex& b,
                             RayCounts& counts) const {
    ++counts.shadow;
    // From a's point (off its surface toward b) to b's (off its surface toward a).
    Point3 from = a.p, to = b.p;
    Vector3 d;
    double d2;
    if (!a.direction_to(b, &d, &d2)) return false;
    Ray ray;
    if (a.kind == PathVertex::Kind::kSurface) {
        ray = spawn(a.sv.isect, d, a.time);
        from = ray.origin;
    } else {
        ray = Ray(from, d);
        ray.time = a.time;
    }
    if (b.infinite) return !scene_.occluded(ray, 0, kInfinity);
    if (b.kind == PathVertex::Kind::kSurface)
        to = b.p + Vector3(face_forward(b.ng, -d)) * b.sv.isect.error;
    else if (b.on_surface())
        to =
            b.p + Vector3(face_forward(b.ng, -d)) * (1e-9 * (max_abs_component(b.p) + 1));
    Vector3 e = to - from;
    double len = length(e);
    if (!(len > 0)) return false;
    ray.direction = e / len;
    return !scene_.occluded(ray, 0, len * (1 - 1e-9));
}

Color BdptIntegrator::connect(PathVertex* lv, PathVertex* cv, int s, int t,
                              Sampler& sampler, RayCounts& counts, double* x, double* y,
                              const SampledWavelengths* lambda) const {
    if (t > 1 && s != 0 && cv[t - 1].kind == PathVertex::Kind::kLight) return {};
    Color L;
    PathVertex sampled;
    if (s == 0) {
        const PathVertex& pt = cv[t - 1];
        if (pt.kind == PathVertex::Kind::kSurface && !pt.light &&
            pt.sv.isect.material->emissive()) {
            // An emitter no light stands for (inside CSG): only this strategy finds it.
            return emitted(pt, cv[t - 2], lambda) * pt.beta;
        }
        if (pt.is_light()) L = emitted(pt, cv[t - 2], lambda) * pt.beta;
    } else if (t == 1) {
        const PathVertex& qs = lv[s - 1];
        Point2 u = sampler.get_2d();
        if (!qs.connectible() || qs.infinite) return {};
        auto wi = scene_.camera().sample_wi(qs.p, u);
        if (!wi || !(wi->pdf > 0) || wi->We == 0) return {};
        sampled.kind = PathVertex::Kind::kCamera;
        sampled.p = wi->p_lens;
        sampled.beta = Color(wi->We / wi->pdf);
        sampled.time = qs.time;
        if (qs.kind == PathVertex::Kind::kSurface)
            L = qs.beta * vertex_f(qs, sampled, TransportMode::kImportance) *
                sampled.beta * absdot(wi->wi, qs.ns);
        else  // a light's own point (s = 1 is skipped, so this does not happen)
            return {};
        if (L.is_black() || !visible(qs, sampled, counts)) return {};
        *x = wi->x;
        *y = wi->y;
    } else if (s == 1) {
        const PathVertex& pt = cv[t - 1];
        double ul = sampler.get_1d();
        Point2 u = sampler.get_2d();
        if (!pt.connectible() || !lights_) return {};
        auto chosen = lights_->sample(LightSampleContext{}, ul);
        if (!chosen || !(chosen->pmf > 0)) return {};
        LightSampleContext ctx{pt.p, pt.ng};
        auto li = chosen->light->sample_li(ctx, u);
        if (!li || !(li->pdf > 0) || li->L.is_black()) return {};
        sampled.kind = PathVertex::Kind::kLight;
        sampled.light = chosen->light;
        sampled.time = pt.time;
        Color Ls = lambda ? chosen->light->spectral(li->L, *lambda) : li->L;
        sampled.beta = Ls / (li->pdf * chosen->pmf);
        sampled.infinite = std::isinf(li->distance);
        if (sampled.infinite) {
            sampled.toward = li->wi;
            sampled.p = li->p_light;
        } else {
            sampled.p = li->p_light;
            sampled.ng = li->ng_light;
            sampled.ns = li->n_light;
        }
        sampled.pdf_fwd = pdf_light_origin(sampled, pt);
        L = pt.beta * vertex_f(pt, sampled, TransportMode::kRadiance) * sampled.beta *
            absdot(li->wi, pt.ns);
        if (L.is_black() || !visible(pt, sampled, counts)) return {};
    } else {
        const PathVertex &qs = lv[s - 1], &pt = cv[t - 1];
        if (!qs.connectible() || !pt.connectible()) return {};
        L = qs.beta * vertex_f(qs, pt, TransportMode::kImportance) *
            vertex_f(pt, qs, TransportMode::kRadiance) * pt.beta;
        if (L.is_black()) return {};
        Vector3 d;
        double d2;
        if (!qs.direction_to(pt, &d, &d2)) return {};
        double g = 1 / d2;
        if (qs.on_surface()) g *= absdot(qs.ns, d);
        if (pt.on_surface()) g *= absdot(pt.ns, d);
        L *= g;
        if (L.is_black() || !visible(pt, qs, counts)) return {};
    }
    if (L.is_black()) return {};
    if (only_s_ >= 0) return L;  // one strategy alone: unweighted
    return L * mis_weight(lv, cv, sampled, s, t);
}

bool BdptIntegrator::inside_light_cylinder(const PathVertex& end,
                                           const PathVertex& next) const {
    const Light* l = end.light;
    if (!l && !scene_.infinite_lights().empty()) l = scene_.infinite_lights().front();
    Point3 c;
    double r;
    if (auto* env = dynamic_cast<const EnvironmentLight*>(l)) {
        c = env->center(), r = env->radius();
    } else if (auto* dir = dynamic_cast<const DirectionalLight*>(l)) {
        c = dir->center(), r = dir->radius();
    } else {
        return true;
    }
    Vector3 d = end.toward, x = next.p - c;
    return length_squared(x - d * dot(x, d)) <= r * r;
}

double BdptIntegrator::mis_weight(PathVertex* lv, PathVertex* cv, PathVertex& sampled,
                                  int s, int t) const {
    if (s + t == 2) return 1;
    // The sampled endpoint of the s = 1 or t = 1 strategy stands in for the subpath's
    // (by reference: a vertex is over a kilobyte).
    auto L = [&](int i) -> PathVertex& { return s == 1 && i == 0 ? sampled : lv[i]; };
    auto C = [&](int i) -> PathVertex& { return t == 1 && i == 0 ? sampled : cv[i]; };
    PathVertex* qs = s > 0 ? &L(s - 1) : nullptr;
    PathVertex* pt = t > 0 ? &C(t - 1) : nullptr;
    PathVertex* qs_minus = s > 1 ? &L(s - 2) : nullptr;
    PathVertex* pt_minus = t > 1 ? &C(t - 2) : nullptr;
    // The connection's vertices scatter into the connection: not delta there.
    Scoped<bool> a2, a3;
    if (pt) a2 = Scoped<bool>(&pt->delta, false);
    if (qs) a3 = Scoped<bool>(&qs->delta, false);
    // The reverse densities the connection gives the vertices next to it.
    Scoped<double> a4, a5, a6, a7;
    if (pt)
        a4 = Scoped<double>(&pt->pdf_rev, s > 0 ? pdf(*qs, qs_minus, *pt)
                                                : pdf_light_origin(*pt, *pt_minus));
    if (pt_minus)
        a5 = Scoped<double>(&pt_minus->pdf_rev,
                            s > 0 ? pdf(*pt, qs, *pt_minus) : pdf_light(*pt, *pt_minus));
    if (qs) a6 = Scoped<double>(&qs->pdf_rev, pdf(*pt, pt_minus, *qs));
    if (qs_minus) a7 = Scoped<double>(&qs_minus->pdf_rev, pdf(*qs, pt, *qs_minus));
    // A path from a light at infinity reaches the scene only inside the cylinder its
    // disk sweeps: an unbounded plane's points past it come from no light path, so the
    // strategies that would start one there (two or more light vertices) are out.
    int max_light = s + t;
    const PathVertex& end = s == 0 ? C(t - 1) : L(0);
    const PathVertex* next = s == 0 ? (t > 1 ? &C(t - 2) : nullptr)
                                    : (s > 1 ? &L(1) : (t > 0 ? &C(t - 1) : nullptr));
    if (end.infinite && next && !inside_light_cylinder(end, *next)) max_light = 1;
    // The balance heuristic over the strategies that make this path.
    double sum = 0, ri = 1;
    for (int i = t - 1; i > 0; --i) {
        ri *= remap0(C(i).pdf_rev) / remap0(C(i).pdf_fwd);
        if (s + t - i > max_light) break;
        if (!C(i).delta && !C(i - 1).delta) sum += ri;
    }
    ri = 1;
    for (int i = s - 1; i >= 0; --i) {
        ri *= remap0(L(i).pdf_rev) / remap0(L(i).pdf_fwd);
        bool delta_light = i > 0 ? L(i - 1).delta : L(0).is_delta_light();
        if (!L(i).delta && !delta_light) sum += ri;
    }
    return 1 / (1 + sum);
}

// --- one pixel sample ---

Color BdptIntegrator::li(const Ray& ray, Sampler& sampler, ThreadStats& stats,
                         AovSample* aov, SampledWavelengths* lambda) const {
    thread_local std::vector<PathVertex> cam_buf, light_buf;
    if (cam_buf.size() < size_t(max_depth_ + 2)) cam_buf.resize(max_depth_ + 2);
    if (light_buf.size() < size_t(max_depth_ + 1)) light_buf.resize(max_depth_ + 1);
    PathVertex* cv = cam_buf.data();
    PathVertex* lv = light_buf.data();
    RayCounts& counts = stats.rays;
    int nc = camera_subpath(ray, sampler, counts, cv, aov, lambda);
    int nl = light_subpath(ray.time, sampler, counts, lv, lambda);
    Color L;
    const double limit =
        opt_.clamp > 0 ? std::min(opt_.clamp, kMaxSampleValue) : kMaxSampleValue;
    for (int t = 1; t <= nc; ++t)
        for (int s = 0; s <= nl; ++s) {
            int depth = s + t - 2;
            if ((s == 1 && t == 1) || depth < 0 || depth > max_depth_) continue;
            if (only_s_ >= 0 && (s != only_s_ || t != only_t_)) continue;
            double x = 0, y = 0;
            Color c = connect(lv, cv, s, t, sampler, counts, &x, &y, lambda);
            if (t != 1) {
                L += c;
            } else if (!c.is_black() && film_ && std::isfinite(c.r) &&
                       std::isfinite(c.g) && std::isfinite(c.b)) {
                // A splat goes to the film directly: in RGB, whatever the transport.
                if (lambda) c = lambda->to_rgb(c);
                double m = std::max({std::abs(c.r), std::abs(c.g), std::abs(c.b)});
                if (m > limit) c *= limit / m;
                // The camera's importance is normalized over the whole image, whose
                // pixels' light paths all splat; a crop window traces those of its own
                // pixels only, so each stands for full / crop of them.
                if (opt_.crop.active())
                    c *= double(opt_.crop.full_width) * opt_.crop.full_height /
                         (double(opt_.width) * opt_.height);
                int px = std::clamp(int(x), 0, film_->width() - 1);
                int py = std::clamp(int(y), 0, film_->height() - 1);
                film_->add_splat(px, py, c);
            }
        }
    return L;
}

}  // namespace snell
