#include "snell/integrators/integrator.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "snell/util/fork_join.h"

namespace snell {

TileIntegrator::TileIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                               std::unique_ptr<Filter> filter)
    : Integrator(scene), sampler_(std::move(sampler)), filter_(std::move(filter)) {}

void TileIntegrator::render(uint64_t first, uint64_t end, Film* film,
                            std::atomic<uint64_t>* done,
                            std::vector<ThreadStats>* stats) {
    const RenderOptions& opt = scene_.options;
    int width = film->width(), height = film->height();
    int tiles_x = (width + kTile - 1) / kTile;
    bool aovs = film->aovs() != 0;
    bool spectral = opt.spectral;
    double clamp = opt.clamp > 0 ? std::min(opt.clamp, kMaxSampleValue) : kMaxSampleValue;
    tbb::enumerable_thread_specific<ThreadStats> thread_stats;
    tbb::enumerable_thread_specific<std::unique_ptr<Sampler>> samplers(
        [this] { return sampler_->clone(); });

    auto render_tile = [&](const WorkItem& item) {
        const int tile = item.tile;
        const uint64_t first = item.first, end = item.end;
        const Camera& camera = item.camera ? *item.camera : scene_.camera();
        const bool lens = camera.has_lens(), moving = camera.has_shutter();
        Sampler& sampler = *samplers.local();
        ThreadStats& ts = thread_stats.local();
        int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
        int x1 = std::min(x0 + kTile, width), y1 = std::min(y0 + kTile, height);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x)
                for (uint64_t i = first; i < end; ++i) {
                    sampler.start_pixel_sample({x, y}, i);
                    FilterSample fs = filter_->sample(sampler.get_pixel_2d());
                    Point2 lu{0.5, 0.5};
                    if (lens) lu = sampler.get_2d();
                    double t = moving ? sampler.get_1d() : 0;
                    double exposure;
                    Ray ray = camera.pixel({x, y}, fs.p, lu.x, lu.y, &exposure);
                    ray.time = camera.time(t);
                    AovSample aov;
                    if (exposure == 0) {  // a lens's aperture blocked it: no light
                        film->add_sample(x, y, Color(0), fs.weight,
                                         aovs ? &aov : nullptr);
                        continue;
                    }
                    Color L;
                    if (spectral) {
                        // The wavelengths take the sample's next dimension; the path's
                        // values at them become linear sRGB here, before the film.
                        auto lambda =
                            SampledWavelengths::sample_visible(sampler.get_1d());
                        L = lambda.to_rgb(
                            li(ray, sampler, ts, aovs ? &aov : nullptr, &lambda));
                        if (aovs) aov.albedo = lambda.to_rgb(aov.albedo * lambda.d65());
                    } else {
                        L = li(ray, sampler, ts, aovs ? &aov : nullptr, nullptr);
                    }
                    L *= exposure;
                    if (!std::isfinite(L.r) || !std::isfinite(L.g) ||
                        !std::isfinite(L.b)) {
                        ++ts.nonfinite;  // never reaches the film
                        continue;
                    }
                    double m = std::max({std::abs(L.r), std::abs(L.g), std::abs(L.b)});
                    if (m > clamp) {
                        L *= clamp / m;
                        ++ts.clamped;
                    }
                    film->add_sample(x, y, L, fs.weight, aovs ? &aov : nullptr);
                }
        done->fetch_add(uint64_t(x1 - x0) * (y1 - y0) * (end - first),
                        std::memory_order_relaxed);
    };
    for_each_tile(first, end, render_tile, film);
    for (const ThreadStats& s : thread_stats) stats->push_back(s);
}

void Integrator::for_each_tile(uint64_t first, uint64_t end,
                               const std::function<void(const WorkItem&)>& render_item,
                               Film* film) const {
    ForkJoin fj;
    if (!queue_) {
        tbb::parallel_for(0, tile_count(film->width(), film->height()), [&](int t) {
            ForkJoin::Task task;
            render_item({t, first, end});
        });
    } else {
        // One task per thread, each taking items from the queue until it is empty.
        tbb::parallel_for(0, tbb::this_task_arena::max_concurrency(), [&](int) {
            ForkJoin::Task task;
            for (WorkItem w; (w = queue_->next()).tile >= 0;) {
                try {
                    render_item(w);
                } catch (...) {
                    if (queue_->failed) queue_->failed();
                    throw;
                }
                queue_->finished(w, *film);
            }
        });
    }
    fj.joined();
}

std::unique_ptr<Sampler> make_scene_sampler(const Scene& scene) {
    const RenderOptions& o = scene.options;
    std::string name = o.sampler;
    if (name.empty()) {
        const IntegratorInfo* info = find_integrator(o.integrator);
        name = info ? info->sampler : "independent";
    }
    if (!o.crop.active()) return make_sampler(name, o.samples, o.seed, o.width);
    // A crop window's pixels draw the numbers of the full image's pixels they are, so
    // that a cropped render is exactly that part of the full one.
    auto inner = make_sampler(name, o.samples, o.seed, o.crop.full_width);
    if (!inner) return nullptr;
    return std::make_unique<OffsetSampler>(std::move(inner), Pixel{o.crop.x0, o.crop.y0});
}

std::unique_ptr<Filter> make_scene_filter(const Scene& scene) {
    return make_filter(scene.options.filter, scene.options.filter_radius);
}

std::string integrator_list() {
    std::string s;
    for (const IntegratorInfo& i : integrators())
        if (i.available) s += (s.empty() ? "" : ", ") + std::string(i.name);
    return s;
}

const IntegratorInfo* find_integrator(std::string_view name) {
    for (const IntegratorInfo& i : integrators())
        if (name == i.name) return &i;
    return nullptr;
}

}  // namespace snell
