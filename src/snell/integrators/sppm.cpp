#include "snell/integrators/sppm.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <vector>

#include "snell/lights/light.h"
#include "snell/math/random.h"
#include "snell/sampling/sobol.h"
#include "snell/scene/input_error.h"
#include "snell/util/fixed_point.h"
#include "snell/util/fork_join.h"
#include "snell/util/memory_limit.h"

namespace snell {
namespace {

constexpr double kAlpha = 2.0 / 3.0;  // the share of new photons a pixel keeps

// The grid cell of a point.
struct Grid {
    Point3 lo;
    double cell = 1;
    int res[3] = {1, 1, 1};
    std::vector<std::vector<uint32_t>> buckets;
    size_t hash(int x, int y, int z) const {
        uint64_t h = uint64_t(uint32_t(x)) * 73856093u ^
                     uint64_t(uint32_t(y)) * 19349663u ^
                     uint64_t(uint32_t(z)) * 83492791u;
        return size_t(h % buckets.size());
    }
    void cell_of(const Point3& p, int c[3]) const {
        for (int k = 0; k < 3; ++k)
            c[k] = std::clamp(int(std::floor((p[k] - lo[k]) / cell)), 0, res[k] - 1);
    }
};

}  // namespace

// Every pixel's state between iterations, and the AOVs of the first.
struct SppmIntegrator::State {
    // A pixel's state (pbrt-v3's SPPMPixel).
    struct Pixel {
        double radius = 0;
        Color ld;   // emission and direct light the camera paths gathered, summed
        Color tau;  // the flux estimate's numerator, rescaled as the radius shrinks
        double n = 0;
        // This iteration's visible point: where the camera path met a non-specular
        // surface.
        bool valid = false;
        IsectPoint isect;
        MaterialContext ctx;
        Vector3 wo;
        Color beta;              // in a spectral render, at the iteration's wavelengths
        bool hero_only = false;  // the camera path kept its hero wavelength alone
        // This iteration's photons within the radius: their flux and their number.
        __int128 phi[3] = {0, 0, 0};
        uint64_t m = 0;
    };
    std::vector<Pixel> px;
    std::vector<AovSample> aov;
    uint64_t iterations = 0;
};

namespace {

// The state's bytes: "SPPM", a version, the pixel count, the iterations, whether AOVs
// follow, then per pixel its radius, the two sums and n (and the AOVs): native doubles,
// so that a resumed render continues from exactly these numbers.
constexpr uint32_t kStateMagic = 0x4d505053, kStateVersion = 1;
constexpr size_t kPixelDoubles = 8, kAovDoubles = 7;

template <class T>
void put(std::string& out, const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

}  // namespace

SppmIntegrator::~SppmIntegrator() = default;

std::string SppmIntegrator::state() const {
    std::string out;
    if (!state_) return out;
    const State& st = *state_;
    put(out, kStateMagic);
    put(out, kStateVersion);
    put(out, uint64_t(st.px.size()));
    put(out, st.iterations);
    put(out, uint32_t(st.aov.empty() ? 0 : 1));
    out.reserve(out.size() + st.px.size() * 8 * (kPixelDoubles + kAovDoubles));
    for (const State::Pixel& p : st.px) {
        for (double v :
             {p.radius, p.ld.r, p.ld.g, p.ld.b, p.tau.r, p.tau.g, p.tau.b, p.n})
            put(out, v);
    }
    for (const AovSample& a : st.aov)
        for (double v : {a.albedo.r, a.albedo.g, a.albedo.b, a.normal.x, a.normal.y,
                         a.normal.z, a.depth})
            put(out, v);
    return out;
}

bool SppmIntegrator::restore(const std::string& bytes, uint64_t next_sample) {
    if (bytes.empty()) {  // a fresh start only
        state_.reset();
        return next_sample == 0;
    }
    const size_t pixels = size_t(scene_.options.width) * size_t(scene_.options.height);
    const size_t head = 4 + 4 + 8 + 8 + 4;
    if (bytes.size() < head) return false;
    uint32_t magic, version, has_aov;
    uint64_t count, iterations;
    const char* at = bytes.data();
    auto get = [&](auto* v) {
        std::memcpy(v, at, sizeof *v);
        at += sizeof *v;
    };
    get(&magic), get(&version), get(&count), get(&iterations), get(&has_aov);
    if (magic != kStateMagic || version != kStateVersion || count != pixels ||
        iterations != next_sample || has_aov > 1 ||
        bytes.size() != head + pixels * 8 * (kPixelDoubles + (has_aov ? kAovDoubles : 0)))
        return false;
    auto st = std::make_unique<State>();
    st->iterations = iterations;
    st->px.resize(pixels);
    for (State::Pixel& p : st->px) {
        double v[kPixelDoubles];
        for (double& x : v) get(&x);
        p.radius = v[0], p.ld = Color(v[1], v[2], v[3]), p.tau = Color(v[4], v[5], v[6]);
        p.n = v[7];
        if (!(p.radius > 0) || !std::isfinite(p.radius)) return false;
    }
    if (has_aov) {
        st->aov.resize(pixels);
        for (AovSample& a : st->aov) {
            double v[kAovDoubles];
            for (double& x : v) get(&x);
            a.albedo = Color(v[0], v[1], v[2]);
            a.normal = Vector3(v[3], v[4], v[5]);
            a.depth = v[6];
        }
    }
    state_ = std::move(st);
    return true;
}

SppmIntegrator::SppmIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                               std::unique_ptr<Filter> filter)
    : TransportIntegrator(scene, std::move(sampler), std::move(filter)),
      lights_(make_light_sampler("power", scene.transport_lights())) {
    const RenderOptions& o = scene.options;
    photons_ =
        o.photons > 0 ? uint64_t(o.photons) : uint64_t(o.width) * uint64_t(o.height);
    radius0_ = o.photon_radius;
    if (!(radius0_ > 0)) {
        Bounds3 b = scene.bounds();
        double diag = b.empty() || !b.is_finite() ? 1 : length(b.diagonal());
        radius0_ = std::max(diag, 1e-6) / 200;
    }
}

void SppmIntegrator::render(uint64_t first, uint64_t end, Film* film,
                            std::atomic<uint64_t>* done,
                            std::vector<ThreadStats>* stats) {
    if (queue_)
        throw InputError(
            "snell: error: the sppm integrator's photons reach every pixel, so its tiles "
            "cannot be shared between processes yet; render it on one machine");
    const Camera& camera = scene_.camera();
    const int width = film->width(), height = film->height();
    const size_t pixels = size_t(width) * size_t(height);
    const bool aovs = film->aovs() != 0;
    // The iterations run in order: a pass continues the state the last one left (or a
    // checkpoint's), and only the first starts afresh.
    if (first == 0) {
        check_memory(uint64_t(pixels) * sizeof(State::Pixel),
                     "the sppm integrator's pixels");
        state_ = std::make_unique<State>();
        state_->px.resize(pixels);
        for (State::Pixel& p : state_->px) p.radius = radius0_;
        state_->aov.resize(aovs ? pixels : 0);
    } else if (!state_ || state_->iterations != first || state_->px.size() != pixels ||
               state_->aov.size() != (aovs ? pixels : 0)) {
        throw InputError(
            "snell: error: the sppm integrator continues its iterations in order; it "
            "cannot start at iteration " +
            std::to_string(first));
    }
    std::vector<State::Pixel>& px = state_->px;
    std::vector<AovSample>& aov = state_->aov;
    const bool lens = camera.has_lens(), moving = camera.has_shutter();
    tbb::enumerable_thread_specific<ThreadStats> thread_stats;
    tbb::enumerable_thread_specific<std::unique_ptr<Sampler>> samplers(
        [this] { return sampler_->clone(); });
    const int max_depth = opt_.max_depth;
    const bool spectral = opt_.spectral;

    for (uint64_t iter = first; iter < end; ++iter) {
        // A spectral render gives every camera path and photon of an iteration the same
        // hero wavelengths, so that a photon's flux and a visible point's throughput are
        // at the same wavelengths where they meet; the iterations stratify the spectrum
        // (van der Corput's sequence over the iterations, rotated by the seed).
        double u_lambda = std::ldexp(double(sobol::reverse_bits(uint32_t(iter))), -32) +
                          Rng(opt_.seed ^ 0x9e3779b97f4a7c15ull, 0).uniform();
        const SampledWavelengths lambda_iter =
            SampledWavelengths::sample_visible(u_lambda - std::floor(u_lambda));
        // 1. Camera paths to the visible points.
        {
            ForkJoin fj;
            tbb::parallel_for(size_t(0), size_t(height), [&](size_t y) {
                ForkJoin::Task task;
                Sampler& sampler = *samplers.local();
                RayCounts& counts = thread_stats.local().rays;
                for (int x = 0; x < width; ++x) {
                    State::Pixel& p = px[y * width + x];
                    p.valid = false;
                    sampler.start_pixel_sample({x, int(y)}, iter);
                    FilterSample fs = filter_->sample(sampler.get_pixel_2d());
                    Point2 lu{0.5, 0.5};
                    if (lens) lu = sampler.get_2d();
                    double t = moving ? sampler.get_1d() : 0;
                    double exposure;  // 0 where a lens blocks the ray
                    Ray ray = camera.pixel({x, int(y)}, fs.p, lu.x, lu.y, &exposure);
                    ray.time = camera.time(t);
                    ++counts.primary;
                    Color beta(exposure), ld;
                    bool specular = true;
                    MediumStack media;
                    Vertex v;
                    SampledWavelengths lambda = lambda_iter;
                    SampledWavelengths* lw = spectral ? &lambda : nullptr;
                    for (int depth = 0; depth <= max_depth; ++depth) {
                        ShapeHit hit;
                        bool found = scene_.intersect(ray, 0, kInfinity, &hit);
                        media.absorb(found ? hit.t : kInfinity, &beta, lw);
                        if (!found) {
                            if (specular)
                                for (const Light* l : scene_.infinite_lights())
                                    ld += beta * (lw ? l->spectral(l->Le(ray), *lw)
                                                     : l->Le(ray));
                            break;
                        }
                        make_vertex(ray, hit, media, &v, lw);
                        if (aovs && depth == 0 && iter == 0) {
                            AovSample& a = aov[y * width + x];
                            record_aov(v, hit.t, &a);
                            if (lw) a.albedo = lw->to_rgb(a.albedo * lw->d65());
                        }
                        Vector3 wo = -ray.direction;
                        if (specular && v.isect.material->emissive()) {
                            const Material& m = *v.isect.material;
                            Color Le = m.emitted(v.isect, wo);
                            ld += beta * (lw ? m.spectral_emission(Le, *lw) : Le);
                        }
                        if (v.bsdf.empty()) break;
                        if (v.bsdf.has_non_specular()) {
                            // Direct light by light sampling alone: photons bring the
                            // rest (they land from their second bounce on).
                            ld += beta * sample_direct(v, wo, ray.time, sampler, counts,
                                                       SampleLobes::kAll, false);
                            p.valid = true;
                            p.isect = v.isect;
                            p.wo = wo;
                            p.beta = beta;
                            p.ctx = v.ctx;
                            p.ctx.lambda = nullptr;  // the deposits give their own
                            p.hero_only = lambda.secondary_terminated();
                            break;
                        }
                        double uc = sampler.get_1d();
                        Point2 u = sampler.get_2d();
                        auto bs = v.bsdf.sample(wo, uc, u);
                        if (!bs || !(bs->pdf > 0)) break;
                        beta *= bs->f * (absdot(bs->wi, v.bsdf.frame().z) / bs->pdf);
                        specular = bs->specular();
                        ray = continue_path(v, wo, bs->wi, ray.time, &media, counts);
                        if (beta.is_black()) break;
                    }
                    if (lw) ld = lw->to_rgb(ld);
                    if (std::isfinite(ld.r) && std::isfinite(ld.g) && std::isfinite(ld.b))
                        p.ld += ld;
                    if (p.valid && p.beta.is_black()) p.valid = false;
                }
            });
            fj.joined();
        }
        // 2. A hashed grid over the visible points' spheres.
        Grid grid;
        {
            Bounds3 b;
            double rmax = 0;
            for (const State::Pixel& p : px)
                if (p.valid) {
                    b.extend(p.isect.point);
                    rmax = std::max(rmax, p.radius);
                }
            if (!b.empty()) {
                grid.cell = 2 * rmax;
                grid.lo = b.lo - Vector3(rmax, rmax, rmax);
                for (int k = 0; k < 3; ++k) {
                    double extent = b.hi[k] - b.lo[k] + 2 * rmax;
                    grid.res[k] =
                        std::clamp(int(std::ceil(extent / grid.cell)), 1, 1 << 20);
                }
                grid.buckets.resize(std::max<size_t>(pixels, 1));
                for (size_t i = 0; i < pixels; ++i) {
                    const State::Pixel& p = px[i];
                    if (!p.valid) continue;
                    Vector3 r(p.radius, p.radius, p.radius);
                    int c0[3], c1[3];
                    grid.cell_of(p.isect.point - r, c0);
                    grid.cell_of(p.isect.point + r, c1);
                    for (int z = c0[2]; z <= c1[2]; ++z)
                        for (int y = c0[1]; y <= c1[1]; ++y)
                            for (int x = c0[0]; x <= c1[0]; ++x)
                                grid.buckets[grid.hash(x, y, z)].push_back(uint32_t(i));
                }
            }
        }
        // 3. Photons (none needed when no pixel has a visible point).
        if (!grid.buckets.empty()) {
            ForkJoin fj;
            const uint64_t chunk = 1024;
            uint64_t chunks = (photons_ + chunk - 1) / chunk;
            tbb::parallel_for(uint64_t(0), chunks, [&](uint64_t ci) {
                ForkJoin::Task task;
                RayCounts& counts = thread_stats.local().rays;
                Bsdf bsdf;
                for (uint64_t j = ci * chunk; j < std::min(photons_, (ci + 1) * chunk);
                     ++j) {
                    Rng rng(opt_.seed ^ (0x5bd1e995ull * (iter + 1)), j);
                    auto u2d = [&] { return Point2{rng.uniform(), rng.uniform()}; };
                    double ul = rng.uniform();
                    Point2 u1 = u2d(), u2 = u2d();
                    double time = camera.time(moving ? rng.uniform() : 0);
                    if (!lights_) break;
                    auto chosen = lights_->sample(LightSampleContext{}, ul);
                    if (!chosen || !(chosen->pmf > 0)) continue;
                    auto le = chosen->light->sample_le(u1, u2, time);
                    if (!le || !(le->pdf_pos > 0) || !(le->pdf_dir > 0) ||
                        le->L.is_black())
                        continue;
                    SampledWavelengths lambda = lambda_iter;
                    SampledWavelengths* lw = spectral ? &lambda : nullptr;
                    if (lw) le->L = chosen->light->spectral(le->L, *lw);
                    bool surface = le->ng.x != 0 || le->ng.y != 0 || le->ng.z != 0;
                    double cos = surface ? absdot(le->n, le->ray.direction) : 1;
                    Color beta =
                        le->L * (cos / (chosen->pmf * le->pdf_pos * le->pdf_dir));
                    Ray ray = le->ray;
                    ++counts.primary;
                    MediumStack media;
                    Vertex v;
                    for (int depth = 0; depth <= max_depth; ++depth) {
                        ShapeHit hit;
                        bool found = scene_.intersect(ray, 0, kInfinity, &hit);
                        media.absorb(found ? hit.t : kInfinity, &beta, lw);
                        if (!found) break;
                        make_vertex(ray, hit, media, &v, lw);
                        Vector3 wi = -ray.direction;
                        if (depth > 0) {
                            // Deposit at the visible points whose sphere holds the hit.
                            int c[3];
                            grid.cell_of(v.isect.point, c);
                            for (uint32_t i : grid.buckets[grid.hash(c[0], c[1], c[2])]) {
                                State::Pixel& p = px[i];
                                double r2 = p.radius * p.radius;
                                if (length_squared(p.isect.point - v.isect.point) > r2)
                                    continue;
                                SampledWavelengths at = lambda_iter;
                                MaterialContext ctx = p.ctx;
                                if (lw) ctx.lambda = &at;
                                make_bsdf(*p.isect.material, p.isect, ctx, &bsdf);
                                Color phi = beta * bsdf.f(p.wo, wi);
                                if (lw) {
                                    // The whole path (camera, visible point, photon)
                                    // keeps the hero alone if any part of it does.
                                    if (p.hero_only || lambda.secondary_terminated())
                                        at.terminate_secondary();
                                    phi = at.to_rgb(p.beta * phi);
                                }
                                if (phi.is_black() || !std::isfinite(phi.r) ||
                                    !std::isfinite(phi.g) || !std::isfinite(phi.b))
                                    continue;
                                __int128 f[3] = {to_fixed(phi.r), to_fixed(phi.g),
                                                 to_fixed(phi.b)};
                                std::lock_guard<std::mutex> hold(stripe_lock(i));
                                for (int k = 0; k < 3; ++k) p.phi[k] += f[k];
                                ++p.m;
                            }
                        }
                        if (v.bsdf.empty()) {
                            cross(v, &media);
                            ray = spawn(v.isect, ray.direction, ray.time);
                            continue;
                        }
                        // Drawn in their own statements: a call's arguments are
                        // evaluated in an order the compiler chooses, and the image
                        // must not depend on the compiler.
                        Point2 ub = u2d();
                        double uc = rng.uniform();
                        auto bs = v.bsdf.sample(wi, uc, ub, TransportMode::kImportance);
                        if (!bs || !(bs->pdf > 0)) break;
                        Vector3 ns(v.bsdf.frame().z);
                        double corr = importance_shading_factor(wi, bs->wi, ns,
                                                                v.isect.geometric_normal);
                        Color bnew = beta * bs->f * (absdot(bs->wi, ns) / bs->pdf * corr);
                        // Russian roulette on the change of throughput (pbrt-v3); the
                        // channels' mean where they are wavelengths.
                        double q =
                            lw ? std::max(0.0, 1 - bnew.average() /
                                                       std::max(beta.average(), 1e-300))
                               : std::max(0.0,
                                          1 - bnew.luminance() /
                                                  std::max(beta.luminance(), 1e-300));
                        if (rng.uniform() < q) break;
                        beta = bnew / (1 - q);
                        ray = continue_path(v, wi, bs->wi, ray.time, &media, counts);
                        if (beta.is_black()) break;
                    }
                }
            });
            fj.joined();
        }
        // 4. Each pixel keeps alpha of its new photons and narrows its radius to match.
        for (State::Pixel& p : px) {
            if (p.m > 0) {
                double n_new = p.n + kAlpha * double(p.m);
                double r_new = p.radius * std::sqrt(n_new / (p.n + double(p.m)));
                Color phi(from_fixed(p.phi[0]), from_fixed(p.phi[1]),
                          from_fixed(p.phi[2]));
                // Spectral deposits already hold the visible point's throughput.
                Color through = spectral ? Color(1) : p.beta;
                p.tau = (p.tau + through * phi) * (r_new * r_new / (p.radius * p.radius));
                p.n = n_new;
                p.radius = r_new;
                p.m = 0;
                p.phi[0] = p.phi[1] = p.phi[2] = 0;
            }
        }
        done->fetch_add(pixels, std::memory_order_relaxed);
    }
    state_->iterations = end;
    // The estimate: the camera paths' light over the iterations, and the photons' flux
    // over the disk of each pixel's final radius. It replaces what the film held (the
    // last pass's estimate, or a checkpoint's).
    film->clear();
    const double iterations = double(end), np = iterations * double(photons_);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const State::Pixel& p = px[size_t(y) * width + x];
            Color L = p.ld / iterations + p.tau / (np * kPi * p.radius * p.radius);
            double m = L.max_component();
            if (!std::isfinite(m)) continue;
            if (m > kMaxSampleValue) L *= kMaxSampleValue / m;
            film->add_sample(x, y, L, 1, aovs ? &aov[size_t(y) * width + x] : nullptr);
        }
    for (const ThreadStats& s : thread_stats) stats->push_back(s);
}

}  // namespace snell
