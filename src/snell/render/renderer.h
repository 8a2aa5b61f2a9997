// Renders a prepared scene with the integrator its options name: the whole sample range
// at once, or (with a time limit) in passes until the limit is passed, on every core or
// the threads asked for, reporting progress. Films of any sample ranges merge exactly,
// so the image is the same for any thread count and any split of the samples.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "snell/image/film.h"
#include "snell/integrators/integrator.h"
#include "snell/scene/scene.h"

namespace snell {

struct RenderStats {
    RayCounts rays;
    double render_seconds = 0;
    double build_seconds = 0;
    int threads = 1;
    uint64_t samples_per_pixel = 0;  // rendered (a time limit decides it)
    uint64_t nonfinite = 0;          // NaN or infinite samples dropped
    uint64_t clamped = 0;            // samples scaled down
    uint64_t next_sample = 0;        // the film holds samples [0, next_sample)
    bool interrupted = false;        // `stop` ended the render before its last sample
    std::string integrator_state;    // with on_pass: Integrator::state() at the end
};

// What a render in passes reports after each pass (for checkpoints).
struct PassInfo {
    const Film& film;
    uint64_t next_sample;  // the film holds samples [0, next_sample) of every pixel...
    const std::vector<uint64_t>& tile_next;         // ... or, when not empty, per tile
    std::function<std::string()> integrator_state;  // Integrator::state(), on demand
};

struct Progress {
    double fraction = 0;         // of the samples asked for (a time limit: of the time)
    double elapsed = 0;          // seconds
    double samples_per_second;   // pixel samples
    uint64_t samples_per_pixel;  // finished passes' total
};
// Called from the calling thread about five times a second.
using ProgressFn = std::function<void(const Progress&)>;

struct RenderRequest {
    uint64_t first_sample = 0;  // render samples [first_sample, end_sample) ...
    uint64_t end_sample = 0;    // ... 0: the scene's render.samples
    double time_limit = 0;      // seconds; > 0: passes from first_sample until past it
    uint32_t aovs = 0;          // AovBits to keep
    ProgressFn progress;
    // A film holding samples [0, first_sample) to continue (a checkpoint's): the
    // result is bit for bit the film of one render of [0, end_sample).
    const Film* resume = nullptr;
    // With `resume`, optionally: per tile, the end of the samples it holds (at least
    // first_sample; a distributed render's checkpoint). The tiles behind the others
    // catch up first.
    const std::vector<uint64_t>* resume_tiles = nullptr;
    // With `resume`: the integrator's state at first_sample (Integrator::restore), for
    // integrators that keep one (sppm).
    const std::string* resume_state = nullptr;
    // With either of these the samples go in passes (of 1, 2, 4 ... 16 per pixel):
    // on_pass is called after each (from the rendering thread, while no sample is in
    // flight), and once `stop` is set the render ends after the pass in flight. A
    // distributed render's rank 0 calls it as work comes back, with the film's per-tile
    // progress when the tiles differ (next_sample is then the least).
    std::function<void(const PassInfo&)> on_pass;
    const std::atomic<bool>* stop = nullptr;
    // Render only the work this queue hands out (the processes of a distributed render,
    // render/distributed.h); not with passes.
    const TileQueue* tiles = nullptr;
};

// The scene must be prepared. Throws InputError for what the integrator cannot do
// (an unknown name, a time limit with a sampler that cannot split its samples).
Film render_film(const Scene& scene, const RenderRequest& request,
                 RenderStats* stats = nullptr);
// The film's image with render.white_balance applied (linear sRGB; the colour space a
// file is written in is its writer's business).
Image film_image(const Film& film, const RenderOptions& options);
// The whole image.
Image render(const Scene& scene, RenderStats* stats = nullptr,
             const ProgressFn& progress = {});

}  // namespace snell
