// Renders a scene (the built-in Whitted demo by default) at a given size, repeatedly,
// with Google Benchmark: `snell_render_bench [--scene FILE] [--width W] [--height H]`.
#include <benchmark/benchmark.h>

#include <cstring>
#include <string>

#include "snell/io/scene_loader.h"
#include "snell/render/renderer.h"

namespace {

std::string g_scene;
int g_width = 1280, g_height = 720;

void BM_Render(benchmark::State& state) {
    auto scene = g_scene.empty() ? snell::load_scene_string(snell::demo_scene_text(),
                                                            "whitted.yaml", ".")
                                 : snell::load_scene_file(g_scene);
    scene->options.width = g_width;
    scene->options.height = g_height;
    scene->options.threads = static_cast<int>(state.range(0));
    // One ray per pixel, as every row of docs/performance.md's Whitted table (the demo
    // scene itself antialiases adaptively).
    scene->options.antialias_depth = 0;
    scene->prepare();
    snell::RenderStats stats;
    uint64_t rays = 0;
    for (auto _ : state) {
        snell::Image f = snell::render(*scene, &stats);
        benchmark::DoNotOptimize(f.pixels.data());
        rays += stats.rays.total();
    }
    state.counters["rays_per_second"] =
        benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
    state.counters["rays_per_frame"] = static_cast<double>(stats.rays.total());
}
BENCHMARK(BM_Render)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    std::vector<char*> rest;
    for (int i = 0; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--scene") && i + 1 < argc)
            g_scene = argv[++i];
        else if (!std::strcmp(argv[i], "--width") && i + 1 < argc)
            g_width = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--height") && i + 1 < argc)
            g_height = std::atoi(argv[++i]);
        else
            rest.push_back(argv[i]);
    }
    int n = static_cast<int>(rest.size());
    benchmark::Initialize(&n, rest.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
