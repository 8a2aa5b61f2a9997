#include "snell/render/renderer.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "snell/scene/input_error.h"
#include "snell/spectrum/white_balance.h"

namespace snell {

Film render_film(const Scene& scene, const RenderRequest& req, RenderStats* stats) {
    const RenderOptions& opt = scene.options;
    const IntegratorInfo* info = find_integrator(opt.integrator);
    if (!info || !info->available)
        throw InputError("snell: error: the integrator '" + opt.integrator +
                         "' is not available; this snell has: " + integrator_list());
    if (opt.spectral && !info->spectral)
        throw InputError("snell: error: render.spectral: the '" + opt.integrator +
                         "' integrator renders in RGB");
    std::unique_ptr<Integrator> integrator = info->create(scene);
    uint64_t first = req.first_sample;
    uint64_t end = req.end_sample ? req.end_sample : uint64_t(opt.samples);
    bool timed = req.time_limit > 0;
    bool in_passes = timed || req.on_pass || req.stop;
    if ((in_passes || first != 0) && !integrator->splittable())
        throw InputError("snell: error: " + integrator->unsplittable_reason());
    if (first > end) throw InputError("snell: error: the first sample is past the last");
    if (req.tiles && in_passes)
        throw InputError(
            "snell: error: a distributed render takes neither --time-limit nor "
            "--checkpoint yet");
    if (req.tiles) integrator->set_tile_queue(req.tiles);
    if ((req.resume || first != 0) &&
        !integrator->restore(req.resume_state ? *req.resume_state : std::string(), first))
        throw InputError("snell: error: the render to resume does not hold the '" +
                         opt.integrator + "' integrator's state at sample " +
                         std::to_string(first));
    Film film(opt.width, opt.height, req.aovs);
    if (req.resume) {
        if (req.resume->width() != opt.width || req.resume->height() != opt.height ||
            req.resume->aovs() != req.aovs)
            throw InputError("snell: error: the film to resume has another size or AOVs");
        film = *req.resume;
    }
    // Tiles a per-tile resume left behind the others catch up first, to the most any
    // tile holds; the passes go on from there.
    uint64_t catch_up = first;
    if (req.resume_tiles) {
        if (!req.resume ||
            req.resume_tiles->size() != size_t(tile_count(opt.width, opt.height)))
            throw InputError("snell: error: the tiles to resume do not match the image");
        for (uint64_t n : *req.resume_tiles) {
            if (n < first) throw InputError("snell: error: a tile to resume is behind");
            catch_up = std::max(catch_up, n);
        }
        if (catch_up > end)
            throw InputError(
                "snell: error: the film to resume holds more samples of "
                "some tiles than the render asks for");
    }
    const std::vector<uint64_t> uniform;
    auto pass_done = [&](uint64_t next) {
        if (req.on_pass)
            req.on_pass(
                PassInfo{film, next, uniform, [&] { return integrator->state(); }});
    };
    int threads = opt.threads > 0 ? opt.threads : tbb::this_task_arena::max_concurrency();
    std::vector<ThreadStats> per_thread;
    std::atomic<uint64_t> done{0};
    uint64_t pixels = uint64_t(opt.width) * opt.height;
    std::atomic<uint64_t> passes_done{first};

    auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    };
    const uint64_t last =
        req.end_sample ? req.end_sample : (timed ? uint64_t(1) << 22 : end);
    tbb::task_arena arena(threads);
    auto work = [&] {
        arena.execute([&] {
            uint64_t from = first;
            if (catch_up > first) {
                std::atomic<int> next_tile{0};
                const std::vector<uint64_t>& at = *req.resume_tiles;
                TileQueue behind;
                behind.next = [&] {
                    for (int t; (t = next_tile.fetch_add(1)) < int(at.size());)
                        if (at[size_t(t)] < catch_up)
                            return WorkItem{t, at[size_t(t)], catch_up};
                    return WorkItem{};
                };
                behind.finished = [](const WorkItem&, Film&) {};
                integrator->set_tile_queue(&behind);
                integrator->render(first, catch_up, &film, &done, &per_thread);
                integrator->set_tile_queue(req.tiles);
                from = catch_up;
                passes_done = from;
                pass_done(from);
            }
            if (!in_passes) {
                integrator->render(from, end, &film, &done, &per_thread);
                passes_done = end;
                return;
            }
            // Passes of growing size (1, 2, 4 ... 16 samples), stopping at the first
            // that ends past the time limit or after `stop` was set, or at end_sample
            // (without one, a time limit renders up to 2^22).
            uint64_t s = from, size = 1;
            while (s < last) {
                uint64_t e = std::min(last, s + size);
                integrator->render(s, e, &film, &done, &per_thread);
                s = e;
                passes_done = s;
                pass_done(s);
                if (timed && elapsed() >= req.time_limit) break;
                if (req.stop && req.stop->load()) break;
                size = std::min<uint64_t>(size * 2, 16);
            }
        });
    };
    auto report = [&] {
        double t = elapsed();
        Progress p;
        p.elapsed = t;
        uint64_t d = done.load();
        p.samples_per_second = t > 0 ? d / t : 0;
        p.samples_per_pixel = passes_done.load();
        // A resumed render counts the samples its film already held.
        p.fraction =
            timed ? std::min(1.0, t / req.time_limit)
                  : double(d + pixels * first) / std::max<uint64_t>(1, pixels * end);
        req.progress(p);
    };
    if (req.progress) {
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
            report();
        lock.unlock();
        worker.join();
        if (error) std::rethrow_exception(error);
        report();
    } else {
        work();
    }
    if (stats) {
        *stats = RenderStats();
        stats->render_seconds = elapsed();
        stats->build_seconds = scene.build_seconds();
        stats->threads = threads;
        stats->samples_per_pixel = passes_done.load() - first;
        stats->next_sample = passes_done.load();
        stats->interrupted = req.stop && req.stop->load() && passes_done.load() < last;
        if (req.on_pass) stats->integrator_state = integrator->state();
        for (const ThreadStats& t : per_thread) {
            stats->rays += t.rays;
            stats->nonfinite += t.nonfinite;
            stats->clamped += t.clamped;
        }
    }
    return film;
}

Image render(const Scene& scene, RenderStats* stats, const ProgressFn& progress) {
    RenderRequest req;
    req.progress = progress;
    return film_image(render_film(scene, req, stats), scene.options);
}

Image film_image(const Film& film, const RenderOptions& options) {
    Image image = film.image();
    if (options.white_balance.empty()) return image;
    std::string error;
    std::optional<Mat3> m = white_balance_matrix(options.white_balance, &error);
    if (!m) throw InputError("render.white_balance: " + error);
    for (Color& c : image.pixels) c = *m * c;
    return image;
}

}  // namespace snell
