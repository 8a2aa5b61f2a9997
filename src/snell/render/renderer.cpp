#include "snell/render/renderer.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "snell/math/random.h"

namespace snell {
namespace {

constexpr int kTile = 16;

// Position of sample k of n inside a pixel: the centre for one sample, otherwise a
// jittered cell of a ceil(sqrt(n))-wide grid of strata.
void sample_position(int k, int n, Rng& rng, double* sx, double* sy) {
    if (n == 1) {
        *sx = *sy = 0.5;
        return;
    }
    int nx = static_cast<int>(std::ceil(std::sqrt(double(n))));
    int ny = (n + nx - 1) / nx;
    *sx = (k % nx + rng.uniform()) / nx;
    *sy = (k / nx + rng.uniform()) / ny;
}

}  // namespace

bool integrator_known(const std::string& name) { return name == "whitted"; }

Film render(const Scene& scene, RenderStats* stats, const ProgressFn& progress) {
    const RenderOptions& opt = scene.options;
    if (!integrator_known(opt.integrator))
        throw std::invalid_argument("unknown integrator '" + opt.integrator + "'");
    WhittedIntegrator integrator(scene);
    const Camera& camera = scene.camera();
    Film film(opt.width, opt.height);
    int tiles_x = (opt.width + kTile - 1) / kTile,
        tiles_y = (opt.height + kTile - 1) / kTile;
    int tiles = tiles_x * tiles_y;
    int threads = opt.threads > 0 ? opt.threads : tbb::this_task_arena::max_concurrency();
    tbb::enumerable_thread_specific<RayCounts> counts;
    std::atomic<int> done{0};
    bool lens = scene.camera_desc.aperture > 0;

    auto render_tile = [&](int tile) {
        RayCounts& rc = counts.local();
        int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
        int x1 = std::min(x0 + kTile, opt.width), y1 = std::min(y0 + kTile, opt.height);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                uint64_t pixel = uint64_t(y) * opt.width + x;
                Rng rng(mix64(opt.seed) ^ pixel, pixel);
                Color sum;
                for (int s = 0; s < opt.samples; ++s) {
                    double sx, sy, lu = 0.5, lv = 0.5;
                    sample_position(s, opt.samples, rng, &sx, &sy);
                    if (lens) lu = rng.uniform(), lv = rng.uniform();
                    sum += integrator.radiance(camera.generate(x + sx, y + sy, lu, lv),
                                               rng, rc);
                }
                film.at(x, y) = sum / opt.samples;
            }
        done.fetch_add(1, std::memory_order_relaxed);
    };

    auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    };
    tbb::task_arena arena(threads);
    auto work = [&] {
        arena.execute(
            [&] { tbb::parallel_for(0, tiles, [&](int t) { render_tile(t); }); });
    };
    if (progress) {
        std::mutex mu;
        std::condition_variable cv;
        bool finished = false;
        std::exception_ptr error;
        std::thread worker([&] {
            try {
                work();
            } catch (...) {
                error = std::current_exception();
            }
            std::lock_guard lock(mu);
            finished = true;
            cv.notify_one();
        });
        std::unique_lock lock(mu);
        while (
            !cv.wait_for(lock, std::chrono::milliseconds(200), [&] { return finished; }))
            progress(double(done.load()) / tiles, elapsed());
        lock.unlock();
        worker.join();
        if (error) std::rethrow_exception(error);
        progress(1.0, elapsed());
    } else {
        work();
    }
    if (stats) {
        stats->render_seconds = elapsed();
        stats->build_seconds = scene.build_seconds();
        stats->threads = threads;
        stats->rays = RayCounts();
        for (const RayCounts& c : counts) stats->rays += c;
    }
    return film;
}

}  // namespace snell
