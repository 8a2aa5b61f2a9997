#include "snell/integrators/whitted.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "snell/sampling/sampler.h"
#include "snell/scene/input_error.h"
#include "snell/shading/fresnel.h"
#include "snell/util/fork_join.h"

namespace snell {

bool MediumStack::contains(uint64_t object) const {
    for (int i = 0; i < size_; ++i)
        if (m_[i].object == object) return true;
    return false;
}

void MediumStack::push(const Medium& m) {
    if (size_ == kCapacity) {
        for (int i = 1; i < size_; ++i) m_[i - 1] = m_[i];
        --size_;
    }
    m_[size_++] = m;
}

void MediumStack::remove(uint64_t object) {
    for (int i = size_ - 1; i >= 0; --i)
        if (m_[i].object == object) {
            for (int j = i + 1; j < size_; ++j) m_[j - 1] = m_[j];
            --size_;
            return;
        }
}

WhittedIntegrator::WhittedIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                                     std::unique_ptr<Filter> filter)
    : TileIntegrator(scene, std::move(sampler), std::move(filter)), opt_(scene.options) {
    for (const auto& m : scene.materials)
        if (m->chapter.opacity < 1) all_opaque_ = false;
}

void WhittedIntegrator::render(uint64_t first, uint64_t end, Film* film,
                               std::atomic<uint64_t>* done,
                               std::vector<ThreadStats>* stats) {
    if (opt_.antialias_depth == 0) {
        TileIntegrator::render(first, end, film, done, stats);
        return;
    }
    if (first != 0 || end != 1)
        throw InputError(
            "snell: error: render.antialias samples each pixel adaptively, "
            "so render.samples must be 1 (it is " +
            std::to_string(end) + ")");
    if (film->aovs())
        throw InputError(
            "snell: error: AOVs (--aov) are not written with render.antialias");
    render_adaptive(film, done, stats);
}

std::string WhittedIntegrator::unsplittable_reason() const {
    if (opt_.antialias_depth > 0)
        return "render.antialias samples each pixel adaptively in one pass, so the image "
               "cannot be rendered in passes (--time-limit, --checkpoint, --resume)";
    return TileIntegrator::unsplittable_reason();
}

// Whitted's adaptive supersampling: rays through the corners of each pixel; where the
// four corners of a square differ by more than the threshold, its four quarters are
// traced the same way, down to 1/2^depth of a pixel; a square's colour is the mean of its
// quarters', a leaf's the mean of its corners. Corners lie on a lattice of 2^depth steps
// per pixel, traced once each (and once per tile that shares them): each lattice point's
// random numbers (area lights, lens, shutter) come from its own stream, so the image is
// the same on any number of threads.
void WhittedIntegrator::render_adaptive(Film* film, std::atomic<uint64_t>* done,
                                        std::vector<ThreadStats>* stats) {
    const int n = 1 << opt_.antialias_depth;
    const double threshold = opt_.antialias_threshold;
    const int width = film->width(), height = film->height();
    const int tiles_x = (width + kTile - 1) / kTile;
    const double clamp =
        opt_.clamp > 0 ? std::min(opt_.clamp, kMaxSampleValue) : kMaxSampleValue;
    tbb::enumerable_thread_specific<ThreadStats> thread_stats;
    struct Lattice {
        std::vector<Color> value;
        std::vector<char> known;
    };
    tbb::enumerable_thread_specific<Lattice> lattices;
    tbb::enumerable_thread_specific<IndependentSampler> samplers(
        [this] { return IndependentSampler(1, opt_.seed); });

    for_each_tile(
        0, 1,  // one pass; the lattice decides the samples
        [&](const WorkItem& item) {
            const int tile = item.tile;
            const Camera& camera = item.camera ? *item.camera : scene_.camera();
            const bool lens = camera.has_lens(), moving = camera.has_shutter();
            IndependentSampler& sampler = samplers.local();
            ThreadStats& ts = thread_stats.local();
            const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
            const int x1 = std::min(x0 + kTile, width), y1 = std::min(y0 + kTile, height);
            const int lw = (x1 - x0) * n + 1, lh = (y1 - y0) * n + 1;
            // The lattice, kept per thread (at depth 6 a tile's is 1025^2 points).
            Lattice& lattice = lattices.local();
            lattice.value.resize(size_t(lw) * lh);
            lattice.known.assign(size_t(lw) * lh, 0);
            std::vector<Color>& value = lattice.value;
            std::vector<char>& known = lattice.known;
            // The radiance through lattice point (X, Y) of this tile.
            auto corner = [&](int X, int Y) -> const Color& {
                size_t k = size_t(Y) * lw + X;
                if (!known[k]) {
                    int gx = x0 * n + X, gy = y0 * n + Y;
                    int px = std::min(gx / n, width - 1),
                        py = std::min(gy / n, height - 1);
                    sampler.start_pixel_sample({px, py}, uint64_t(gy - py * n) * (n + 1) +
                                                             uint64_t(gx - px * n));
                    Point2 lu{0.5, 0.5};
                    if (lens) lu = sampler.get_2d();
                    double t = moving ? sampler.get_1d() : 0;
                    // The lattice point's position in the full image (the same
                    // figure as an uncropped render's, when cropped).
                    double exposure;
                    Ray ray = camera.generate(double(gx + camera.crop_x() * n) / n,
                                              double(gy + camera.crop_y() * n) / n, lu.x,
                                              lu.y, &exposure);
                    ray.time = camera.time(t);
                    Color L = exposure == 0
                                  ? Color(0)
                                  : li(ray, sampler, ts, nullptr, nullptr) * exposure;
                    if (!std::isfinite(L.r) || !std::isfinite(L.g) ||
                        !std::isfinite(L.b)) {
                        ++ts.nonfinite;
                        L = Color(0);
                    }
                    double m = std::max({std::abs(L.r), std::abs(L.g), std::abs(L.b)});
                    if (m > clamp) {
                        L *= clamp / m;
                        ++ts.clamped;
                    }
                    value[k] = L;
                    known[k] = 1;
                }
                return value[k];
            };
            auto differ = [threshold](const Color* c) {
                for (int ch = 0; ch < 3; ++ch) {
                    double lo = 1, hi = 0;
                    for (int i = 0; i < 4; ++i) {
                        double v = std::clamp(c[i][ch], 0.0, 1.0);
                        lo = std::min(lo, v), hi = std::max(hi, v);
                    }
                    if (hi - lo > threshold) return true;
                }
                return false;
            };
            auto square = [&](auto& self, int X, int Y, int s) -> Color {
                Color c[4] = {corner(X, Y), corner(X + s, Y), corner(X, Y + s),
                              corner(X + s, Y + s)};
                if (s == 1 || !differ(c)) return (c[0] + c[1] + c[2] + c[3]) * 0.25;
                int h = s / 2;
                return (self(self, X, Y, h) + self(self, X + h, Y, h) +
                        self(self, X, Y + h, h) + self(self, X + h, Y + h, h)) *
                       0.25;
            };
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x)
                    film->add_sample(x, y, square(square, (x - x0) * n, (y - y0) * n, n),
                                     1);
            done->fetch_add(uint64_t(x1 - x0) * (y1 - y0), std::memory_order_relaxed);
        },
        film);
    for (const ThreadStats& s : thread_stats) stats->push_back(s);
}

Color WhittedIntegrator::li(const Ray& ray, Sampler& sampler, ThreadStats& stats,
                            AovSample* aov, SampledWavelengths*) const {
    ++stats.rays.primary;
    if (aov) {
        ShapeHit hit;
        if (scene_.intersect(ray, 0, kInfinity, &hit)) {
            IsectPoint isect;
            scene_.fill(ray, hit, &isect);
            const ChapterModel& m = isect.material->chapter;
            aov->albedo = m.color->evaluate(isect) * m.diffuse;
            aov->normal = Vector3(isect.normal);
            aov->depth = hit.t;
        }
    }
    return trace({ray, 1, 0}, MediumStack(), sampler, stats.rays);
}

Color WhittedIntegrator::miss(const Ray& ray) const {
    // An environment light, where the scene has one, is what rays that escape see.
    if (const Light* env = scene_.environment()) return env->Le(ray);
    return opt_.background;
}

namespace {

// A secondary ray from a surface point, offset past the point's rounding error to the
// side it travels into (slides 42-43), and marked with the primitive it leaves.
WhittedRay spawn(const IsectPoint& isect, const Normal3& side, const Vector3& dir,
                 double strength, int depth, double time) {
    Ray r(isect.point + Vector3(side) * isect.error, dir);
    r.time = time;
    r.origin_shape = isect.shape;
    r.origin_prim = isect.prim;
    return {r, strength, depth};
}

// Enters or leaves the medium of `shape` when the ray crosses its surface.
void cross_interface(MediumStack* media, uint64_t object, const ChapterModel& m,
                     bool entering) {
    if (entering)
        media->push({object, m.ior, m.absorption});
    else
        media->remove(object);
}

}  // namespace

Color WhittedIntegrator::trace(const WhittedRay& wray, const MediumStack& media,
                               Sampler& sampler, RayCounts& counts) const {
    const Ray& ray = wray.ray;
    if (wray.depth > opt_.max_depth) return miss(ray);
    ShapeHit hit;
    bool found = scene_.intersect(ray, 0, kInfinity, &hit);
    // Beer-Lambert absorption over the distance travelled in the current medium.
    Color atten = beer_lambert(media.absorption(), found ? hit.t : kInfinity);
    if (!found) return miss(ray) * atten;

    IsectPoint isect;
    scene_.fill(ray, hit, &isect);
    // Surfaces that coincide with a transmissive one (a glass standing on a table, glass
    // in water) are found here: an opaque one is what the ray meets; a transmissive one
    // is crossed together with the first, so the ray refracts from the medium before
    // both to the medium after both.
    std::optional<IsectPoint> touching;
    if (isect.material->chapter.transmissive()) {
        Ray probe = ray;
        probe.origin_shape = kNoShape;
        probe.skip_shape = hit.shape;
        ShapeHit other;
        double w = 4 * isect.error;
        if (scene_.intersect(probe, hit.t - w, hit.t + w, &other)) {
            IsectPoint oi;
            scene_.fill(ray, other, &oi);
            if (oi.material->chapter.transmissive())
                touching = oi;
            else
                isect = oi;
        }
    }
    const ChapterModel& m = isect.material->chapter;
    const Vector3& d = ray.direction;
    // Two-sided shading: normals turned toward the incoming ray.
    Normal3 n = face_forward(isect.normal, -d);
    Normal3 ng = face_forward(isect.geometric_normal, -d);
    Color surface = m.color->evaluate(isect);
    Color result = local_color(wray, isect, n, surface, sampler, counts);

    Color wr = m.reflect, wt = m.transmit;
    if (wr.is_black() && wt.is_black()) return result * atten;
    double strength = wray.strength * atten.max_component();

    // Indices on both sides, and the media behind the interface.
    bool entering = dot(d, isect.geometric_normal) < 0;
    MediumStack behind = media;
    double n1, n2;
    if (entering) {
        n1 = media.ior();
        n2 = m.ior;
    } else {
        n1 = media.contains(isect.object_key) ? media.ior() : m.ior;
        behind.remove(isect.object_key);
        n2 = behind.ior();
    }
    if (m.transmissive()) {
        if (entering) cross_interface(&behind, isect.object_key, m, true);
        if (touching) {
            bool oe = dot(d, touching->geometric_normal) < 0;
            cross_interface(&behind, touching->object_key, touching->material->chapter,
                            oe);
            if (!entering) n1 = media.ior();
        }
        n2 = behind.ior();
    }

    double cos_i = -dot(d, n);
    std::optional<Vector3> refracted = refract(d, n, n1, n2);
    if (m.fresnel) {
        double r = refracted ? fresnel_dielectric(cos_i, n1, n2) : 1;
        wr *= r;
        wt *= 1 - r;
    }

    if (!wr.is_black()) {
        double s = strength * wr.max_component();
        if (s >= opt_.min_strength) {
            Vector3 dir = reflect(d, n);
            if (dot(dir, ng) <= 0) dir = reflect(d, ng);  // shading normal tilted too far
            ++counts.reflection;
            result += wr * trace(spawn(isect, ng, dir, s, wray.depth + 1, ray.time),
                                 media, sampler, counts);
        }
    }
    if (!wt.is_black()) {
        double s = strength * wt.max_component();
        if (s >= opt_.min_strength) {
            ++counts.refraction;
            if (refracted) {
                result +=
                    wt * trace(spawn(isect, -ng, *refracted, s, wray.depth + 1, ray.time),
                               behind, sampler, counts);
            } else {
                // Total internal reflection without Fresnel: the refracted ray becomes a
                // mirror ray that keeps the transmitted weight (15.1, slide 16).
                Vector3 dir = reflect(d, n);
                if (dot(dir, ng) <= 0) dir = reflect(d, ng);
                result += wt * trace(spawn(isect, ng, dir, s, wray.depth + 1, ray.time),
                                     media, sampler, counts);
            }
        }
    }
    return result * atten;
}

Color WhittedIntegrator::local_color(const WhittedRay& wray, const IsectPoint& isect,
                                     const Normal3& n, const Color& surface,
                                     Sampler& sampler, RayCounts& counts) const {
    const ChapterModel& m = isect.material->chapter;
    Color c = m.emission + surface * opt_.ambient * m.ambient;
    Vector3 view = -wray.ray.direction;
    for (const auto& light : scene_.lights) {
        int ns = light->sample_count();
        for (int k = 0; k < ns; ++k) {
            double u1 = 0.5, u2 = 0.5;
            if (ns > 1) {
                Point2 u = sampler.get_2d();
                u1 = u.x, u2 = u.y;
            }
            LightSample ls;
            if (!light->sample(isect.point, k, u1, u2, &ls)) continue;
            double cos_l = dot(n, ls.wi);
            if (cos_l <= 0) continue;  // light behind the surface
            Normal3 side = face_forward(isect.geometric_normal, ls.wi);
            WhittedRay shadow =
                spawn(isect, side, ls.wi, 1, wray.depth + 1, wray.ray.time);
            double dist = ls.distance;
            if (opt_.terminator_offset && dot(ls.wi, Vector3(isect.normal)) > 0 &&
                length_squared(isect.terminator_offset) > 0) {
                // From the smooth surface the normals describe, to the same light point.
                Ray& r = shadow.ray;
                if (std::isinf(dist)) {
                    r.origin += isect.terminator_offset;
                } else {
                    Point3 target = isect.point + ls.wi * dist;
                    r.origin += isect.terminator_offset;
                    Vector3 d = target - r.origin;
                    dist = length(d);
                    if (!(dist > 0)) continue;
                    r.direction = d / dist;
                }
            }
            Color p = penetration(shadow.ray, dist, counts);
            if (p.is_black()) continue;
            Color local = surface * (m.diffuse * cos_l);
            if (m.specular > 0) {
                Vector3 r = Vector3(n) * (2 * cos_l) - ls.wi;  // L mirrored about N
                double rv = dot(r, view);
                if (rv > 0)
                    local += m.specular_color * (m.specular * std::pow(rv, m.shininess));
            }
            c += p * ls.radiance * local;
        }
    }
    return c;
}

Color WhittedIntegrator::penetration(const Ray& shadow_ray, double dist,
                                     RayCounts& counts) const {
    ++counts.shadow;
    double tmax = std::isinf(dist) ? kInfinity : dist * (1 - 1e-12);
    if (all_opaque_) return scene_.occluded(shadow_ray, 0, tmax) ? Color(0) : Color(1);
    Color p(1);
    Ray r = shadow_ray;
    double tmin = 0;
    for (int crossings = 0; crossings < 1024; ++crossings) {
        ShapeHit hit;
        if (!scene_.intersect(r, tmin, tmax, &hit)) return p;
        IsectPoint isect;
        scene_.fill(r, hit, &isect);
        const ChapterModel& m = isect.material->chapter;
        if (m.opacity >= 1) return Color(0);
        p *= m.color->evaluate(isect) * (1 - m.opacity);
        if (p.max_component() < opt_.shadow_cutoff) return Color(0);
        tmin = hit.t + isect.error;
        r.origin_shape = hit.shape;
        r.origin_prim = hit.prim;
    }
    return Color(0);
}

}  // namespace snell
