// snell: the command line. Parses options, loads the scene, renders, writes the image.
// Exit status: 0 success, 2 bad command line or scene, 1 any other failure.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "snell/image/image_io.h"
#include "snell/io/scene_error.h"
#include "snell/io/scene_loader.h"
#include "snell/render/renderer.h"
#include "snell/scene/instance.h"
#include "snell/version.h"

namespace {

struct RenderArgs {
    std::string scene, out, accel, integrator;
    std::optional<int> width, height, samples, threads, max_depth;
    std::optional<long long> seed;
    bool quiet = false, stats = false;
};

std::string format_time(double s) {
    int t = static_cast<int>(s + 0.5);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%d:%02d", t / 60, t % 60);
    return buf;
}

std::unique_ptr<snell::Scene> load(const std::string& path) {
    if (path.empty())
        return snell::load_scene_string(snell::demo_scene_text(), "whitted.yaml", ".");
    return snell::load_scene_file(path);
}

int cmd_render(const RenderArgs& a) {
    auto scene = load(a.scene);
    snell::RenderOptions& o = scene->options;
    auto bad = [](const std::string& msg) {
        std::cerr << "snell: error: " << msg << "\n";
        return 2;
    };
    if (a.width) o.width = *a.width;
    if (a.height) o.height = *a.height;
    if (a.samples) o.samples = *a.samples;
    if (a.threads) o.threads = *a.threads;
    if (a.max_depth) o.max_depth = *a.max_depth;
    if (a.seed) o.seed = static_cast<uint64_t>(*a.seed);
    if (!a.accel.empty()) o.accelerator = a.accel;
    if (!a.integrator.empty()) o.integrator = a.integrator;
    if (int64_t(o.width) * o.height > snell::kMaxPixels)
        return bad("an image of " + std::to_string(o.width) + "x" +
                   std::to_string(o.height) + " pixels is larger than the limit");
    if (!snell::integrator_known(o.integrator))
        return bad("unknown integrator '" + o.integrator + "' (this snell has: whitted)");
    std::string out = a.out.empty() ? scene->name + ".png" : a.out;
    if (snell::image_format_for(out).empty())
        return bad("cannot tell the format of '" + out +
                   "': use .png, .exr, .pfm or .ppm");
    if (!scene->prepare()) return bad("unknown accelerator '" + o.accelerator + "'");

    bool tty = isatty(STDERR_FILENO) && !a.quiet;
    snell::ProgressFn progress;
    if (tty) {
        progress = [](double f, double elapsed) {
            int width = 40, filled = static_cast<int>(f * width);
            std::string bar(filled, '#');
            bar.resize(width, '.');
            double eta = f > 0 ? elapsed * (1 - f) / f : 0;
            std::fprintf(stderr, "\r[%s] %3d%%  elapsed %s  eta %s ", bar.c_str(),
                         static_cast<int>(f * 100), format_time(elapsed).c_str(),
                         format_time(eta).c_str());
            std::fflush(stderr);
        };
    }
    snell::RenderStats stats;
    snell::bounds_stats_reset();
    snell::Film film = snell::render(*scene, &stats, progress);
    if (tty) std::fprintf(stderr, "\n");
    snell::write_image(film, out);
    double total = static_cast<double>(stats.rays.total());
    if (!a.quiet)
        std::fprintf(stderr, "snell: wrote %s (%dx%d, %d spp) in %.3f s on %d threads\n",
                     out.c_str(), o.width, o.height, o.samples, stats.render_seconds,
                     stats.threads);
    if (a.stats) {
        std::fprintf(stderr,
                     "rays: primary %llu, reflection %llu, refraction %llu, shadow %llu, "
                     "total %llu\n",
                     (unsigned long long)stats.rays.primary,
                     (unsigned long long)stats.rays.reflection,
                     (unsigned long long)stats.rays.refraction,
                     (unsigned long long)stats.rays.shadow, (unsigned long long)total);
        std::fprintf(stderr, "rays per second: %.3g\n",
                     stats.render_seconds > 0 ? total / stats.render_seconds : 0.0);
        std::fprintf(stderr, "accelerator: %s, build %.3f ms, %zu bytes\n",
                     o.accelerator.c_str(), stats.build_seconds * 1e3,
                     scene->aggregate().memory_bytes());
        snell::BoundsStats bv = snell::bounds_stats_total();
        for (int k = 1; k < snell::kBoundsKinds; ++k)
            if (bv.tests[k] > 0)
                std::fprintf(
                    stderr, "bounding volume %s: %llu tests, %llu rejections (%.1f%%)\n",
                    snell::bounds_kind_name(static_cast<snell::BoundsKind>(k)),
                    (unsigned long long)bv.tests[k], (unsigned long long)bv.rejections[k],
                    100.0 * bv.rejections[k] / bv.tests[k]);
    }
    return 0;
}

int cmd_info(const std::string& path) {
    auto scene = load(path);
    snell::Bounds3 b = scene->bounds();
    std::printf("scene: %s\n", path.empty() ? "(built-in demo)" : path.c_str());
    std::printf("image: %dx%d, %d spp, integrator %s, accelerator %s\n",
                scene->options.width, scene->options.height, scene->options.samples,
                scene->options.integrator.c_str(), scene->options.accelerator.c_str());
    std::printf("objects: %zu\n", scene->shapes().size());
    std::printf("primitives: %llu\n", (unsigned long long)scene->primitive_count());
    std::printf("triangles: %llu\n", (unsigned long long)scene->triangle_count());
    std::printf("lights: %zu\n", scene->lights.size());
    std::printf("materials: %zu\n", scene->materials.size());
    if (b.empty())
        std::printf("bounds: empty\n");
    else
        std::printf("bounds: [%g, %g, %g] - [%g, %g, %g]%s\n", b.lo.x, b.lo.y, b.lo.z,
                    b.hi.x, b.hi.y, b.hi.z,
                    scene->has_unbounded() ? " (plus unbounded planes)" : "");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"snell: a ray tracer after Graphics & Visualization, ch. 15", "snell"};
    app.set_version_flag("--version", std::string("snell ") + SNELL_VERSION);
    app.require_subcommand(1);
    RenderArgs r;
    auto* render =
        app.add_subcommand("render", "render a scene (the built-in demo without SCENE)");
    render->add_option("SCENE", r.scene, "scene file (YAML or JSON)");
    render->add_option("-o,--output", r.out, "output image: .png, .exr, .pfm or .ppm");
    render->add_option("--width", r.width, "image width in pixels")
        ->check(CLI::Range(1, snell::kMaxImageSide));
    render->add_option("--height", r.height, "image height in pixels")
        ->check(CLI::Range(1, snell::kMaxImageSide));
    render->add_option("--samples", r.samples, "samples per pixel")
        ->check(CLI::Range(1, 1 << 16));
    render->add_option("--threads", r.threads, "threads (0: all cores)")
        ->check(CLI::Range(0, 1024));
    render->add_option("--accel", r.accel, "accelerator")
        ->check(CLI::IsMember({"none", "bvh", "grid", "octree"}));
    render->add_option("--integrator", r.integrator, "integrator (whitted)");
    render->add_option("--max-depth", r.max_depth, "maximum recursion depth")
        ->check(CLI::Range(0, 1000));
    render->add_option("--seed", r.seed, "random seed")->check(CLI::NonNegativeNumber);
    render->add_flag("--quiet", r.quiet, "no progress or summary");
    render->add_flag("--stats", r.stats,
                     "print ray counts, rays per second and build time");
    std::string info_scene;
    auto* info =
        app.add_subcommand("info", "validate a scene and print its counts and bounds");
    info->add_option("SCENE", info_scene, "scene file")->required();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        if (*render) return cmd_render(r);
        return cmd_info(info_scene);
    } catch (const snell::SceneError& e) {
        std::cerr << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "snell: error: " << e.what() << "\n";
        return 1;
    }
}
