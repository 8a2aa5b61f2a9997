// Integrators: how a render turns rays into radiance (pbrt-v4's Integrator and
// ImageTileIntegrator). An Integrator renders a range of sample indices of every pixel
// into a Film; TileIntegrator owns that loop: tiles on every core, per pixel and sample
// the sampler positioned at (pixel, index), a camera ray through a position drawn from
// the reconstruction filter, the radiance li() returns, checked and added to the film.
// Every number a sample uses is a function of (seed, pixel, index, dimension), so any
// split of the sample range (threads, passes, processes) sums to the same film.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "snell/image/film.h"
#include "snell/image/filter.h"
#include "snell/sampling/sampler.h"
#include "snell/scene/scene.h"
#include "snell/spectrum/wavelengths.h"

namespace snell {

class Camera;

// Rays traced, by kind.
struct RayCounts {
    uint64_t primary = 0;     // camera rays
    uint64_t reflection = 0;  // the chapter's mirror rays; reflected path segments
    uint64_t refraction = 0;  // refracted rays and transmitted path segments
    uint64_t shadow = 0;      // shadow rays (occlusion tests toward lights)
    RayCounts& operator+=(const RayCounts& o) {
        primary += o.primary, reflection += o.reflection;
        refraction += o.refraction, shadow += o.shadow;
        return *this;
    }
    uint64_t total() const { return primary + reflection + refraction + shadow; }
};

// What one thread of a render accumulates; never shared, so it needs no atomics.
struct alignas(64) ThreadStats {
    RayCounts rays;
    uint64_t nonfinite = 0;  // samples dropped because they were NaN or infinite
    uint64_t clamped = 0;    // samples scaled down to render.clamp or the film's limit
};

// A piece of a render: samples [first, end) of every pixel of one tile, through the
// scene's camera or (an animation's frame) another.
struct WorkItem {
    int tile = -1;  // < 0: no more work
    uint64_t first = 0, end = 0;
    const Camera* camera = nullptr;  // nullptr: the scene's
    int frame = 0;                   // the queue's own bookkeeping
};

// Work handed out one item at a time, for renders shared between processes or resumed
// tile by tile: next() is the next item (tile < 0 when there are no more);
// finished(item, film) is called once the item's samples are all in the film, and may
// take them out of it (Film::take). Both are called from render threads, at once. A
// queue never hands out two items of one tile that could be in flight together.
struct TileQueue {
    std::function<WorkItem()> next;
    std::function<void(const WorkItem& item, Film& film)> finished;
    // Optional: called when rendering an item throws (before the exception goes on), so
    // that next() can hand the other threads no more work: an item that never finishes
    // would otherwise keep a scheduler waiting for it.
    std::function<void()> failed;
};

// Pixels per side of the square tiles the image is rendered in, one task each.
constexpr int kTile = 16;
inline int tile_count(int width, int height) {
    return ((width + kTile - 1) / kTile) * ((height + kTile - 1) / kTile);
}
// The pixels [x0, x1) x [y0, y1) of tile t.
struct TileRect {
    int x0, y0, x1, y1;
};
inline TileRect tile_rect(int t, int width, int height) {
    int tiles_x = (width + kTile - 1) / kTile;
    int x0 = (t % tiles_x) * kTile, y0 = (t / tiles_x) * kTile;
    return {x0, y0, std::min(x0 + kTile, width), std::min(y0 + kTile, height)};
}

class Integrator {
  public:
    explicit Integrator(const Scene& scene) : scene_(scene) {}
    virtual ~Integrator() = default;
    // Adds samples [first, end) of every pixel to `film` (of the scene's image size).
    // `done` counts finished pixel-samples, for progress; `stats` gets one entry per
    // thread that took part.
    virtual void render(uint64_t first, uint64_t end, Film* film,
                        std::atomic<uint64_t>* done, std::vector<ThreadStats>* stats) = 0;
    // Whether render() may be given a range that does not start at 0; if not, why.
    virtual bool splittable() const { return true; }
    virtual std::string unsplittable_reason() const {
        return "the 'jittered' sampler draws each pixel's samples as one stream, so it "
               "cannot render them in passes or ranges (--time-limit, --checkpoint, "
               "--resume); choose "
               "render.sampler: independent, stratified or sobol";
    }

    // What an integrator whose passes build on each other (sppm's radii and flux) holds
    // beyond the film after its last render(), as bytes for a checkpoint, and such
    // bytes restored before render() continues at sample `next_sample`; false if they
    // are not this integrator's state at that sample. An integrator without such state
    // has none to give and accepts only none.
    virtual std::string state() const { return {}; }
    virtual bool restore(const std::string& bytes, uint64_t next_sample) {
        (void)next_sample;
        return bytes.empty();
    }

    // From now on render() renders the items `queue` hands out (each with its own
    // sample range) instead of [first, end) of every tile; nullptr: every tile again.
    void set_tile_queue(const TileQueue* queue) { queue_ = queue; }

  protected:
    // Runs render_item on (t, first, end) for every tile t of the film, or on the items
    // the tile queue hands out, on every thread of the current arena.
    void for_each_tile(uint64_t first, uint64_t end,
                       const std::function<void(const WorkItem&)>& render_item,
                       Film* film) const;

    const Scene& scene_;
    const TileQueue* queue_ = nullptr;
};

class TileIntegrator : public Integrator {
  public:
    TileIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                   std::unique_ptr<Filter> filter);
    void render(uint64_t first, uint64_t end, Film* film, std::atomic<uint64_t>* done,
                std::vector<ThreadStats>* stats) override;
    bool splittable() const override { return sampler_->splittable(); }

    // Radiance along a camera ray. `aov`, when not null, receives what the first hit
    // shows (albedo, normal, depth). In a spectral render `lambda` is the path's
    // wavelengths and the result is its radiance at them (render() takes it to RGB);
    // null for an RGB render.
    virtual Color li(const Ray& ray, Sampler& sampler, ThreadStats& stats, AovSample* aov,
                     SampledWavelengths* lambda) const = 0;

  protected:
    std::unique_ptr<Sampler> sampler_;
    std::unique_ptr<Filter> filter_;
};

// The table of integrators: the one place their names appear.
struct IntegratorInfo {
    const char* name;
    const char* summary;
    bool physically_based;  // reads materials as BSDFs and lights radiometrically
    const char* sampler;    // its default sampler
    bool available;         // false: named by the contract, not built yet
    bool spectral;          // renders render.spectral (hero wavelengths); else RGB only
    std::unique_ptr<Integrator> (*create)(const Scene& scene);
};
std::span<const IntegratorInfo> integrators();
// The entry for `name`, or null.
const IntegratorInfo* find_integrator(std::string_view name);
// "whitted, distributed, path": the available names, for messages.
std::string integrator_list();

// Settles o.spectral for the integrator o names: where the scene did not set
// render.spectral, on when something in it is spectral and the integrator renders
// spectra. "" or why the combination cannot render (spectral asked of an RGB-only
// integrator).
std::string resolve_spectral(RenderOptions& o, const Scene& scene);

// The sampler and filter a scene's options ask for (defaults per integrator).
std::unique_ptr<Sampler> make_scene_sampler(const Scene& scene);
std::unique_ptr<Filter> make_scene_filter(const Scene& scene);

}  // namespace snell
