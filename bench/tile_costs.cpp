// The time each tile of a render takes, for the model of the distributed scheduler
// (bench/mpi_model.py): renders SCENE through a tile queue that hands the tiles out in
// order to the render threads and notes, per tile, the seconds from its hand-out to its
// end. Prints CSV: tile,x0,y0,x1,y1,seconds.
//   snell-tile-costs SCENE [--width W] [--height H] [--samples N] [--threads N]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include "snell/io/scene_loader.h"
#include "snell/render/renderer.h"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::cerr
            << "usage: snell-tile-costs SCENE [--width W] [--height H] [--samples N] "
               "[--threads N]\n";
        return 2;
    }
    try {
        auto scene = snell::load_scene_file(argv[1]);
        snell::RenderOptions& o = scene->options;
        for (int i = 2; i + 1 < argc; i += 2) {
            int v = std::atoi(argv[i + 1]);
            if (!std::strcmp(argv[i], "--width"))
                o.width = v;
            else if (!std::strcmp(argv[i], "--height"))
                o.height = v;
            else if (!std::strcmp(argv[i], "--samples"))
                o.samples = v;
            else if (!std::strcmp(argv[i], "--threads"))
                o.threads = v;
            else {
                std::cerr << "snell-tile-costs: unknown option " << argv[i] << "\n";
                return 2;
            }
        }
        if (!scene->prepare()) return 2;
        using Clock = std::chrono::steady_clock;
        const int total = snell::tile_count(o.width, o.height);
        std::vector<Clock::time_point> start(total);
        std::vector<double> seconds(total, 0);
        std::mutex mu;
        int next = 0;
        snell::TileQueue queue;
        queue.next = [&] {
            std::lock_guard lock(mu);
            if (next >= total) return snell::WorkItem{};
            start[next] = Clock::now();
            int t = next++;
            return snell::WorkItem{t, 0, uint64_t(o.samples)};
        };
        queue.finished = [&](const snell::WorkItem& w, snell::Film&) {
            seconds[w.tile] =
                std::chrono::duration<double>(Clock::now() - start[w.tile]).count();
        };
        snell::RenderRequest req;
        req.tiles = &queue;
        snell::render_film(*scene, req);
        std::printf("tile,x0,y0,x1,y1,seconds\n");
        for (int t = 0; t < total; ++t) {
            snell::TileRect r = snell::tile_rect(t, o.width, o.height);
            std::printf("%d,%d,%d,%d,%d,%.6f\n", t, r.x0, r.y0, r.x1, r.y1, seconds[t]);
        }
    } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
        return 2;
    }
    return 0;
}
