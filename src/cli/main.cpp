// snell: the command line. Parses options, loads the scene, renders, writes the image.
// Exit status: 0 success, 2 bad command line or scene, 1 any other failure, 3 a render
// with a checkpoint stopped by a signal (docs/cli.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <new>
#include <optional>

#include "snell/accel/aggregate.h"
#include "snell/image/image_io.h"
#include "snell/integrators/integrator.h"
#include "snell/io/gltf_scene.h"
#include "snell/io/mitsuba_scene.h"
#include "snell/io/object_builder.h"
#include "snell/io/params.h"
#include "snell/io/pbrt_scene.h"
#include "snell/io/scene_error.h"
#include "snell/io/scene_loader.h"
#include "snell/render/checkpoint.h"
#include "snell/spectrum/color_space.h"
#ifdef SNELL_HAVE_MPI
#include "snell/render/distributed.h"
#endif
#include "snell/render/renderer.h"
#include "snell/sampling/sampler.h"
#include "snell/scene/input_error.h"
#include "snell/scene/instance.h"
#include "snell/util/memory_limit.h"
#include "snell/version.h"

namespace {

// SIGINT or SIGTERM while an image is being written: remove its temporary file (the old
// image, if any, is untouched), then die of the signal as usual.
extern "C" void on_terminating_signal(int sig) {
    snell::remove_partial_output();
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

// With a checkpoint: the first SIGINT or SIGTERM asks the render to stop after the pass
// in flight (then the checkpoint and the image are written); a second one ends it as
// above.
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int sig) {
    g_stop.store(true);
    std::signal(sig, on_terminating_signal);
}

// The exit status of a render stopped by a signal after writing its checkpoint.
constexpr int kExitInterrupted = 3;

struct RenderArgs {
    std::vector<std::string> scenes;
    std::string out, accel, integrator, sampler, aov, memory_limit, seed, spectral;
    std::string checkpoint, resume, frames, camera;
    std::optional<double> frame_time;
    double checkpoint_every = 60;
    bool broadcast_scene = false, progress = false;
    std::optional<int> width, height, samples, threads, max_depth;
    std::optional<double> time_limit, exposure;
    std::string tonemap;
    bool quiet = false, stats = false;
};

// The AOV names of --aov, as film bits.
std::optional<uint32_t> parse_aovs(const std::string& list, std::string* bad) {
    uint32_t mask = 0;
    size_t start = 0;
    while (start <= list.size()) {
        size_t end = list.find(',', start);
        if (end == std::string::npos) end = list.size();
        std::string name = list.substr(start, end - start);
        if (name == "albedo")
            mask |= snell::kAovAlbedo;
        else if (name == "normal")
            mask |= snell::kAovNormal;
        else if (name == "depth")
            mask |= snell::kAovDepth;
        else if (name == "variance")
            mask |= snell::kAovVariance;
        else {
            *bad = name;
            return std::nullopt;
        }
        start = end + 1;
    }
    return mask;
}

std::vector<std::string> names_of(std::span<const char* const> span) {
    return {span.begin(), span.end()};
}

std::string format_time(double s) {
    int t = static_cast<int>(s + 0.5);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%d:%02d", t / 60, t % 60);
    return buf;
}

// This process's part in an MPI job: whether it is one of several, and its rank.
bool distributed() {
#ifdef SNELL_HAVE_MPI
    return snell::distributed::active();
#else
    return false;
#endif
}
int rank() {
#ifdef SNELL_HAVE_MPI
    return snell::distributed::rank();
#else
    return 0;
#endif
}

// "" is the built-in demo, "-" the standard input (relative paths from the current
// folder), anything else a file.
// `text` receives the scene's text (for checkpoints' hash).
std::unique_ptr<snell::Scene> load(const std::string& path, std::string* text,
                                   const snell::LoadOptions& options = {}) {
    if (path.empty()) {
        *text = snell::demo_scene_text();
        return snell::load_scene_string(*text, "whitted.yaml", ".");
    }
    if (path == "-") {
        *text = std::string((std::istreambuf_iterator<char>(std::cin)),
                            std::istreambuf_iterator<char>());
        return snell::load_scene_string(*text, "stdin.yaml", ".");
    }
    if (!options.camera.empty() && !snell::is_gltf_path(path))
        throw snell::InputError(
            "snell: error: --camera chooses among a glTF file's "
            "cameras; " +
            (path.empty() ? std::string("the demo") : path) +
            " is a snell scene, whose camera is its 'camera:'");
    auto scene = snell::load_scene_file(path, options);
    std::ifstream f(path, std::ios::binary);
    *text = std::string((std::istreambuf_iterator<char>(f)),
                        std::istreambuf_iterator<char>());
    return scene;
}

// A failure's status. In an MPI job a rank that fails ends the job: the others would
// wait for it for ever (or, with several scenes, go on to the next scene out of step).
int failed(int status) {
#ifdef SNELL_HAVE_MPI
    if (distributed()) snell::distributed::abort_job(status);
#endif
    return status;
}

int bad(const std::string& msg) {
    std::cerr << "snell: error: " << msg << "\n";
    return failed(2);
}

// "A..B" or "A" (whole numbers, A <= B) as the first and last frame.
std::optional<std::pair<long, long>> parse_frames(const std::string& s) {
    auto number = [](const std::string& t, long* v) {
        if (t.empty() || t.size() > 9 ||
            t.find_first_not_of("0123456789") != std::string::npos)
            return false;
        *v = std::stol(t);
        return true;
    };
    long a = 0, b = 0;
    size_t dots = s.find("..");
    if (dots == std::string::npos) {
        if (!number(s, &a)) return std::nullopt;
        return std::pair{a, a};
    }
    if (!number(s.substr(0, dots), &a) || !number(s.substr(dots + 2), &b) || b < a)
        return std::nullopt;
    return std::pair{a, b};
}

// The file of frame f: the last run of '#' in the file name becomes the frame number,
// zero-padded to the run's length ("shot.###.exr": shot.007.exr); without one the
// number goes before the extension, four digits wide ("shot.exr": shot.0007.exr).
std::string frame_path(const std::string& out, long f) {
    std::filesystem::path p(out);
    std::string name = p.filename().string();
    size_t end = name.rfind('#');
    std::string num;
    if (end != std::string::npos) {
        size_t begin = end;
        while (begin > 0 && name[begin - 1] == '#') --begin;
        num = std::to_string(f);
        if (num.size() < end - begin + 1)
            num.insert(0, end - begin + 1 - num.size(), '0');
        name = name.substr(0, begin) + num + name.substr(end + 1);
    } else {
        num = std::to_string(f);
        if (num.size() < 4) num.insert(0, 4 - num.size(), '0');
        name = p.stem().string() + "." + num + p.extension().string();
    }
    return (p.parent_path() / name).string();
}

// Renders one scene to `out` ("" for the scene's name with .png).
int cmd_render(const RenderArgs& args, const std::string& scene_path, std::string out) {
    // In an MPI job only rank 0 speaks and writes.
    RenderArgs a = args;
    if (rank() != 0) a.quiet = true, a.stats = false;
    if (!a.checkpoint.empty() || !a.resume.empty()) {
        // From the start, so that a signal during loading stops the render after its
        // first pass with a checkpoint too, instead of killing the process.
        g_stop.store(false);
        std::signal(SIGINT, on_stop_signal);
        std::signal(SIGTERM, on_stop_signal);
    }
    std::string scene_text;
    std::unique_ptr<snell::Scene> scene;
#ifdef SNELL_HAVE_MPI
    if (distributed() && a.broadcast_scene &&
        (snell::is_gltf_path(scene_path) || snell::is_pbrt_path(scene_path) ||
         snell::is_mitsuba_path(scene_path)))
        return bad("--broadcast-scene sends snell YAML; convert " + scene_path +
                   " first (snell convert) or let every rank read it");
    if (distributed() && a.broadcast_scene) {
        // Rank 0 reads the scene and sends its text; the meshes and images it names
        // must still be where every rank can read them.
        std::string text;
        if (rank() == 0) {  // the text only: parsing is every rank's, after the broadcast
            if (scene_path.empty()) {
                text = snell::demo_scene_text();
            } else if (scene_path == "-") {
                text = std::string((std::istreambuf_iterator<char>(std::cin)),
                                   std::istreambuf_iterator<char>());
            } else {
                errno = 0;
                std::ifstream f(scene_path, std::ios::binary);
                if (!f)
                    return bad("cannot read '" + scene_path +
                               "': " + (errno ? std::strerror(errno) : "cannot open it"));
                text = std::string((std::istreambuf_iterator<char>(f)),
                                   std::istreambuf_iterator<char>());
            }
        }
        scene_text = snell::distributed::broadcast(text);
        std::filesystem::path p(scene_path.empty() || scene_path == "-" ? "scene.yaml"
                                                                        : scene_path);
        std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
        scene = snell::load_scene_string(scene_text, p.filename().string(), dir);
    } else
#endif
        scene = load(scene_path, &scene_text, snell::LoadOptions{a.camera});
    if (!a.quiet)
        for (const std::string& w : scene->warnings) std::cerr << w << "\n";
    snell::RenderOptions& o = scene->options;
    if ((a.width || a.height) && o.crop.active())
        return bad("--width and --height: this scene renders a crop window of its " +
                   std::to_string(o.crop.full_width) + "x" +
                   std::to_string(o.crop.full_height) +
                   " image, which would no longer match; change its 'image' instead");
    if (a.width) o.width = *a.width;
    if (a.height) o.height = *a.height;
    if (a.samples) o.samples = *a.samples;
    if (a.threads) o.threads = *a.threads;
    if (a.max_depth) o.max_depth = *a.max_depth;
    if (!a.seed.empty()) {
        size_t used = 0;
        unsigned long long v = 0;
        try {
            v = std::stoull(a.seed, &used);
        } catch (...) {
            used = 0;
        }
        if (a.seed[0] == '-' || used != a.seed.size() || used == 0)
            return bad(
                "--seed: expected a whole number from 0 to 18446744073709551615, "
                "found '" +
                a.seed + "'");
        o.seed = v;
    }
    if (!a.accel.empty()) o.accelerator = a.accel;
    if (!a.integrator.empty()) o.integrator = a.integrator;
    if (!a.sampler.empty()) o.sampler = a.sampler;
    if (!a.spectral.empty()) {  // as render.spectral in the scene
        o.spectral = a.spectral == "on";
        scene->spectral_asked = true;
    }
    if (a.exposure) o.exposure = *a.exposure;
    if (!a.tonemap.empty()) o.tonemap = a.tonemap;
    if (int64_t(o.width) * o.height > snell::kMaxPixels)
        return bad("an image of " + std::to_string(o.width) + "x" +
                   std::to_string(o.height) + " pixels is larger than the limit");
    const snell::IntegratorInfo* info = snell::find_integrator(o.integrator);
    if (!info || !info->available)
        return bad("unknown integrator '" + o.integrator +
                   "' (this snell has: " + snell::integrator_list() + ")");
    if (std::string why = snell::resolve_spectral(o, *scene); !why.empty())
        return bad(why);
    if (scene->spectral_used && !o.spectral && !a.quiet)
        std::fprintf(stderr,
                     "snell: note: the scene's dispersion and light spectra are reduced "
                     "to RGB (%s)\n",
                     scene->spectral_asked ? "render.spectral is false"
                                           : "the integrator renders in RGB");
    uint32_t aovs = 0;
    if (!a.aov.empty()) {
        std::string which;
        auto mask = parse_aovs(a.aov, &which);
        if (!mask)
            return bad("--aov: unknown output '" + which +
                       "' (expected albedo, normal, depth, variance)");
        aovs = *mask;
    }
    if (std::string m = snell::over_memory_limit(
            // Rank 0 of an MPI job holds two films: its own tiles' and the others'.
            snell::Film::bytes_needed(o.width, o.height, aovs) *
                (distributed() && rank() == 0 ? 2 : 1),
            "an image of " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                " pixels");
        !m.empty())
        return bad(m);
    if (out.empty()) out = scene->name + ".png";
    std::string format = snell::image_format_for(out);
    if (format.empty())
        return bad("cannot tell the format of '" + out +
                   "': use .png, .exr, .pfm or .ppm");
    if (o.color_space != "srgb" && format != "exr" && format != "pfm")
        return bad("render.color_space: " + o.color_space +
                   " is written to linear outputs (.exr, .pfm); a ." + format +
                   " is sRGB");
    if (aovs && format != "exr" && format != "pfm")
        return bad(
            "--aov needs an .exr output (layers) or .pfm (files beside it), not '" + out +
            "'");
    // What the command line asks for wins over the scene's adaptive antialiasing, which
    // samples each pixel in one pass with one value per pixel (the scene file itself may
    // not ask for both: the loader reports that).
    const bool passes = a.time_limit || !a.checkpoint.empty() || !a.resume.empty();
    if (o.antialias_depth > 0 && o.integrator == "whitted" &&
        ((a.samples && *a.samples > 1) || passes || aovs)) {
        o.antialias_depth = 0;
        if (!a.quiet)
            std::fprintf(stderr,
                         "snell: note: %s replaces the scene's render.antialias\n",
                         a.time_limit            ? "--time-limit"
                         : !a.checkpoint.empty() ? "--checkpoint"
                         : !a.resume.empty()     ? "--resume"
                         : aovs                  ? "--aov"
                                                 : "--samples");
    }
    std::optional<std::pair<long, long>> frames;
    if (!a.frames.empty()) {
        frames = parse_frames(a.frames);
        if (!frames)
            return bad(
                "--frames: expected FIRST..LAST (whole numbers, FIRST <= LAST) or "
                "one frame, found '" +
                a.frames + "'");
        if (passes)
            return bad(
                "--frames renders whole frames: it takes neither --time-limit, "
                "--checkpoint nor --resume");
    }
    if (a.frame_time) o.frame_time = *a.frame_time;
    if (!scene->prepare()) return bad("unknown accelerator '" + o.accelerator + "'");
    if (!a.quiet && scene->lights.empty() && scene->transport_lights().empty())
        std::fprintf(stderr,
                     "snell: warning: %s has no lights: only the ambient term, emission "
                     "and the background will show\n",
                     scene_path.empty() ? "the scene" : scene_path.c_str());

    bool tty = (isatty(STDERR_FILENO) || a.progress) && !a.quiet;
    snell::RenderRequest req;
    req.aovs = aovs;
    if (a.time_limit) req.time_limit = *a.time_limit;
    if (a.time_limit && a.samples) req.end_sample = static_cast<uint64_t>(*a.samples);

    // Checkpoints: --resume continues one (and keeps writing it, unless --checkpoint
    // names another file); --checkpoint writes one every --checkpoint-every seconds,
    // at the end, and when a signal stops the render.
    const std::string checkpoint = a.checkpoint.empty() ? a.resume : a.checkpoint;
    const uint64_t hash = snell::checkpoint_hash(scene_text, o, aovs);
    snell::Checkpoint resumed;
    bool open_ended = a.time_limit && !a.samples;  // a time limit decides the count
    // In an MPI job rank 0 reads the checkpoint and renders on from it; the other ranks
    // render what it hands out and need only the sampler's sample count (below).
    if (!a.resume.empty() && rank() == 0) {
        resumed = snell::read_checkpoint(a.resume);
        const snell::CheckpointState& st = resumed.state;
        if (st.scene_hash != hash)
            return bad("cannot resume from '" + a.resume +
                       "': it belongs to another scene or other render options (the "
                       "scene file's text, the image size, seed, integrator, sampler "
                       "and every other setting that changes pixels must be the same)");
        if (st.open_ended && !a.samples && !a.time_limit)
            return bad("cannot resume from '" + a.resume +
                       "' without --samples or --time-limit: it comes from a render "
                       "that --time-limit stopped, so it does not say how far to go");
        uint64_t end = a.samples ? uint64_t(*a.samples) : st.end_sample;
        uint64_t most = st.next_sample;
        for (uint64_t n : st.tile_next) most = std::max(most, n);
        if (end < most)
            return bad("cannot resume from '" + a.resume + "': it holds " +
                       std::to_string(most) +
                       (most == st.next_sample ? " samples per pixel"
                                               : " samples of some pixels") +
                       " already, more than --samples " + std::to_string(end));
        // The sampler as it began (stratified samplers lay out strata by the count);
        // more samples extend the same sequence.
        o.samples = static_cast<int>(st.sampler_samples);
        req.first_sample = st.next_sample;
        req.end_sample = end;
        req.resume = &resumed.film;
        if (!st.tile_next.empty()) req.resume_tiles = &st.tile_next;
        req.resume_state = &st.integrator_state;
        open_ended = st.open_ended && !a.samples;
    }
#ifdef SNELL_HAVE_MPI
    if (!a.resume.empty() && distributed())
        o.samples = std::stoi(snell::distributed::broadcast(std::to_string(o.samples)));
#endif
    const uint64_t end_sample =
        req.end_sample ? req.end_sample
                       : (a.time_limit ? uint64_t(1) << 22 : uint64_t(o.samples));
    snell::CheckpointState state;
    state.scene_hash = hash;
    state.end_sample = end_sample;
    state.sampler_samples = uint64_t(o.samples);
    state.open_ended = open_ended;
    if (!checkpoint.empty()) {
        req.stop = &g_stop;  // the handlers are in place since the start
        auto last = std::make_shared<std::chrono::steady_clock::time_point>(
            std::chrono::steady_clock::now());
        double every = a.checkpoint_every;
        req.on_pass = [=](const snell::PassInfo& pass) {
            auto now = std::chrono::steady_clock::now();
            if (std::chrono::duration<double>(now - *last).count() < every) return;
            snell::CheckpointState at = state;
            at.next_sample = pass.next_sample;
            at.tile_next = pass.tile_next;
            at.integrator_state = pass.integrator_state();
            snell::write_checkpoint(checkpoint, at, pass.film);
            *last = now;
        };
    }
    if (tty) {
        req.progress = [](const snell::Progress& p) {
            int width = 40, filled = static_cast<int>(p.fraction * width);
            std::string bar(filled, '#');
            bar.resize(width, '.');
            double eta = p.fraction > 0 ? p.elapsed * (1 - p.fraction) / p.fraction : 0;
            std::fprintf(stderr, "\r[%s] %3d%%  elapsed %s  eta %s  %.3g samples/s ",
                         bar.c_str(), static_cast<int>(p.fraction * 100),
                         format_time(p.elapsed).c_str(), format_time(eta).c_str(),
                         p.samples_per_second);
            std::fflush(stderr);
        };
    }
    // One image: the whole render, or one frame of an animation.
    // A film to its file, with the messages (and, with --stats, the statistics).
    auto write_out = [&](const snell::Film& film, const snell::RenderStats& stats,
                         const std::string& out, bool print_stats) -> int {
        snell::DisplayTransform display;
        display.exposure = o.exposure;
        display.tonemap =
            snell::tonemap_from_name(o.tonemap).value_or(snell::ToneMap::kClamp);
        if (!checkpoint.empty()) {
            state.next_sample = stats.next_sample;
            state.integrator_state = stats.integrator_state;
            // The stop handler stays until the image is written: a first signal that
            // comes now, when the render is done, lets the write finish (a second
            // one ends it, removing the partial file).
            snell::write_checkpoint(checkpoint, state, film);
        }
        snell::Image image = snell::film_image(film, o);
        snell::convert_pixels(&image.pixels, o.color_space);
        snell::write_image(image, out, film.aov_layers(), display);
        double total = static_cast<double>(stats.rays.total());
        if (!a.quiet)
            std::fprintf(
                stderr, "snell: wrote %s (%dx%d, %llu spp, %s) in %.3f s on %d threads\n",
                out.c_str(), o.width, o.height,
                (unsigned long long)stats.samples_per_pixel, o.integrator.c_str(),
                stats.render_seconds, stats.threads);
        if (a.stats && print_stats) {
            auto rate = [&](uint64_t n) {
                return stats.render_seconds > 0 ? double(n) / stats.render_seconds : 0.0;
            };
            std::fprintf(
                stderr,
                "rays: primary %llu, reflection %llu, refraction %llu, shadow %llu, "
                "total %llu\n",
                (unsigned long long)stats.rays.primary,
                (unsigned long long)stats.rays.reflection,
                (unsigned long long)stats.rays.refraction,
                (unsigned long long)stats.rays.shadow, (unsigned long long)total);
            std::fprintf(
                stderr,
                "rays per second: %.3g (primary %.3g, reflection %.3g, refraction "
                "%.3g, shadow %.3g)\n",
                rate(stats.rays.total()), rate(stats.rays.primary),
                rate(stats.rays.reflection), rate(stats.rays.refraction),
                rate(stats.rays.shadow));
            std::fprintf(stderr, "samples: %llu per pixel, %.3g per second\n",
                         (unsigned long long)stats.samples_per_pixel,
                         rate(stats.samples_per_pixel * uint64_t(o.width) * o.height));
            if (stats.nonfinite || stats.clamped)
                std::fprintf(stderr,
                             "samples dropped as NaN or infinite: %llu; clamped: %llu\n",
                             (unsigned long long)stats.nonfinite,
                             (unsigned long long)stats.clamped);
            std::fprintf(stderr, "accelerator: %s, build %.3f ms, %zu bytes\n",
                         o.accelerator.c_str(), stats.build_seconds * 1e3,
                         scene->aggregate().memory_bytes());
            if (const auto* ls = scene->light_sampler(); ls)
                std::fprintf(stderr, "lights: %zu sampled by '%s'\n",
                             scene->transport_lights().size(), o.light_sampler.c_str());
            snell::BoundsStats bv = snell::bounds_stats_total();
            for (int k = 1; k < snell::kBoundsKinds; ++k)
                if (bv.tests[k] > 0)
                    std::fprintf(
                        stderr,
                        "bounding volume %s: %llu tests, %llu rejections (%.1f%%)%s\n",
                        snell::bounds_kind_name(static_cast<snell::BoundsKind>(k)),
                        (unsigned long long)bv.tests[k],
                        (unsigned long long)bv.rejections[k],
                        100.0 * bv.rejections[k] / bv.tests[k],
                        // The accelerators' own boxes are these AABBs: what they let
                        // through, the AABB cannot reject (slide 46's culling then
                        // happens in the accelerator; --accel none shows the volume's
                        // own).
                        k == static_cast<int>(snell::BoundsKind::kAabb) &&
                                o.accelerator != "none"
                            ? " (the accelerator's boxes, which are these, cull first)"
                            : "");
        }
        if (stats.interrupted) {
            if (!a.quiet)
                std::fprintf(stderr,
                             "snell: stopped after %llu of %llu samples per pixel; the "
                             "checkpoint is %s (continue with --resume %s)\n",
                             (unsigned long long)stats.next_sample,
                             (unsigned long long)end_sample, checkpoint.c_str(),
                             checkpoint.c_str());
            return kExitInterrupted;
        }
        return 0;
    };
    auto render_to = [&](const std::string& out) -> int {
        snell::RenderStats stats;
        snell::bounds_stats_reset();
        snell::Film film;
        if (distributed()) {
#ifdef SNELL_HAVE_MPI
            film = snell::distributed::render(*scene, req, &stats);
#endif
            if (rank() != 0) return 0;  // its tiles are in rank 0's film (for this frame)
        } else {
            film = snell::render_film(*scene, req, &stats);
        }
        if (tty) std::fprintf(stderr, "\n");
        return write_out(film, stats, out, true);
    };
    if (!frames) return render_to(out);
    // Frame f is the scene at time f * frame_time: the shutter, and the moments of every
    // keyframed motion and of the camera path it spans, move on by that much.
    const snell::CameraDesc base = scene->camera_desc;
#ifdef SNELL_HAVE_MPI
    if (distributed() && snell::distributed::renders_frames_together(o.integrator)) {
        // Every frame's camera first; then all frames' tiles from one queue.
        std::vector<snell::Camera> cameras;
        for (long f = frames->first; f <= frames->second; ++f) {
            double t = double(f) * o.frame_time;
            snell::CameraDesc d = base;
            d.shutter_open += t;
            d.shutter_close += t;
            snell::CameraDesc placed = snell::camera_at(d, d.shutter_open);
            if (std::string why = snell::camera_problem(placed); !why.empty())
                return bad("frame " + std::to_string(f) + " (time " + std::to_string(t) +
                           "): the camera path gives a camera that cannot make an "
                           "image: " +
                           why);
            cameras.push_back(snell::camera_for(placed, o));
        }
        snell::bounds_stats_reset();
        int status = 0;
        snell::RenderStats job;
        snell::distributed::render_frames(
            *scene, cameras, req,
            [&](int k, const snell::Film& film, const snell::RenderStats& st) {
                if (status == 0)
                    status =
                        write_out(film, st, frame_path(out, frames->first + k), false);
            },
            &job);
        if (rank() != 0 || status != 0 || !a.stats) return status;
        std::fprintf(
            stderr,
            "rays (all frames): primary %llu, reflection %llu, refraction %llu, "
            "shadow %llu, total %llu in %.3f s\n",
            (unsigned long long)job.rays.primary, (unsigned long long)job.rays.reflection,
            (unsigned long long)job.rays.refraction, (unsigned long long)job.rays.shadow,
            (unsigned long long)job.rays.total(), job.render_seconds);
        return 0;
    }
#endif
    for (long f = frames->first; f <= frames->second; ++f) {
        double t = double(f) * o.frame_time;
        snell::CameraDesc d = base;
        d.shutter_open += t;
        d.shutter_close += t;
        if (std::string why = snell::camera_problem(snell::camera_at(d, d.shutter_open));
            !why.empty())
            return bad(
                "frame " + std::to_string(f) + " (time " + std::to_string(t) +
                "): the camera path gives a camera that cannot make an image: " + why);
        scene->set_camera(d);
        if (int status = render_to(frame_path(out, f)); status != 0) return status;
    }
    return 0;
}

// snell convert IN.gltf|IN.pbrt OUT.yaml: the YAML the glTF or pbrt front end builds,
// naming the files it reads relative to OUT's folder; written to a temporary name, then
// renamed.
int cmd_convert(const std::string& in, const std::string& out,
                const std::string& camera) {
    namespace fs = std::filesystem;
    bool pbrt = snell::is_pbrt_path(in), mitsuba = snell::is_mitsuba_path(in);
    if (!snell::is_gltf_path(in) && !pbrt && !mitsuba)
        return bad(
            "convert reads glTF files (.gltf, .glb), pbrt-v4 files (.pbrt) and "
            "Mitsuba 3 files (.xml); '" +
            in + "' is none of them (snell YAML needs no conversion)");
    if ((pbrt || mitsuba) && !camera.empty())
        return bad("--camera chooses among a glTF file's cameras; this file has one");
    std::string ext = fs::path(out).extension().string();
    if (ext != ".yaml" && ext != ".yml")
        return bad("convert writes snell YAML: OUT must end in .yaml, not '" + out + "'");
    fs::path out_dir = fs::absolute(fs::path(out)).parent_path();
    std::error_code ec;
    fs::path rel = fs::relative(fs::absolute(in), out_dir, ec);
    if (ec || rel.empty()) rel = fs::absolute(in);
    snell::GltfSceneText g;
    if (pbrt || mitsuba) {
        // The files such a scene names are relative to its folder: named from OUT's.
        fs::path dir = fs::relative(fs::absolute(in).parent_path(), out_dir, ec);
        std::string prefix =
            ec ? fs::absolute(in).parent_path().string() : dir.generic_string();
        if (pbrt) {
            snell::PbrtSceneText p = snell::pbrt_scene(in, prefix);
            g.yaml = p.yaml, g.warnings = p.warnings;
        } else {
            snell::MitsubaSceneText m = snell::mitsuba_scene(in, prefix);
            g.yaml = m.yaml, g.warnings = m.warnings;
        }
    } else {
        g = snell::gltf_scene(in, camera, rel.generic_string());
    }
    for (const std::string& w : g.warnings) std::cerr << w << "\n";
    // The result must load: check it as the renderer would read it from OUT's folder.
    snell::load_scene_string(g.yaml, out, out_dir.string());
    std::string tmp = out + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary);
        f << "# snell scene converted from " << fs::path(in).filename().string() << "\n"
          << g.yaml;
        if (!f.flush()) {
            std::remove(tmp.c_str());
            return bad("cannot write '" + out + "'");
        }
    }
    fs::rename(tmp, out, ec);
    if (ec) {
        std::remove(tmp.c_str());
        return bad("cannot write '" + out + "': " + ec.message());
    }
    return 0;
}

// What this build knows, from the registries the loader and renderer read: one name
// per entry, so the list cannot drift from what `render` accepts.
int cmd_list() {
    auto line = [](const char* what, const std::vector<std::string>& names) {
        std::string s;
        for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
        std::printf("%s: %s\n", what, s.c_str());
    };
    std::vector<std::string> accels(snell::aggregate_names().begin(),
                                    snell::aggregate_names().end());
    std::vector<std::string> integrators;
    for (const snell::IntegratorInfo& i : snell::integrators())
        integrators.emplace_back(i.name);
    line("integrators", integrators);
    line("accelerators", accels);
    line("objects", snell::object_type_names());
    line("materials", snell::material_type_names());
    line("lights", snell::light_type_names());
    return 0;
}

int cmd_info(const std::string& path) {
    std::string text;
    auto scene = load(path, &text);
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
#ifdef SNELL_HAVE_MPI
    snell::distributed::Session mpi(&argc, &argv);  // when started by mpirun or srun
#endif
    std::signal(SIGINT, on_terminating_signal);
    std::signal(SIGTERM, on_terminating_signal);
    CLI::App app{"snell: a ray tracer after Graphics & Visualization, ch. 15", "snell"};
    app.set_version_flag("--version", std::string("snell ") + SNELL_VERSION);
    app.require_subcommand(1);
    RenderArgs r;
    auto* render =
        app.add_subcommand("render", "render a scene (the built-in demo without SCENE)");
    render->add_option("SCENE", r.scenes,
                       "scene files (YAML or JSON; - reads standard input)");
    render->add_option("-o,--output", r.out,
                       "output image: .png, .exr, .pfm or .ppm (a folder for several "
                       "scenes)");
    render->add_option("--width", r.width, "image width in pixels")
        ->check(CLI::Range(1, snell::kMaxImageSide));
    render->add_option("--height", r.height, "image height in pixels")
        ->check(CLI::Range(1, snell::kMaxImageSide));
    render->add_option("--samples", r.samples, "samples per pixel")
        ->check(CLI::Range(1, 1 << 22));
    render->add_option("--threads", r.threads, "threads (0: all cores)")
        ->check(CLI::Range(0, 1024));
    render->add_option("--accel", r.accel, "accelerator")
        ->check(CLI::IsMember(names_of(snell::aggregate_names())));
    std::vector<std::string> integrator_names;
    for (const auto& i : snell::integrators())
        if (i.available) integrator_names.emplace_back(i.name);
    render->add_option("--integrator", r.integrator, "integrator")
        ->check(CLI::IsMember(integrator_names));
    render->add_option("--sampler", r.sampler, "sampler")
        ->check(CLI::IsMember(names_of(snell::sampler_names())));
    render
        ->add_option("--spectral", r.spectral,
                     "on: spectral transport (render.spectral: true), off: RGB")
        ->check(CLI::IsMember({"on", "off"}));
    render->add_option("--aov", r.aov,
                       "extra outputs, comma-separated: albedo, normal, depth, variance "
                       "(EXR layers, or PFM files beside the image)");
    render
        ->add_option("--time-limit", r.time_limit,
                     "render passes until this many seconds have passed (--samples: "
                     "at most that many)")
        ->check(CLI::PositiveNumber);
    render->add_option("--exposure", r.exposure, "stops of exposure for .png and .ppm")
        ->check(CLI::Range(-64.0, 64.0));
    render->add_option("--tonemap", r.tonemap, "tone curve for .png and .ppm")
        ->check(CLI::IsMember(names_of(snell::tonemap_names())));
    render->add_option("--max-depth", r.max_depth, "maximum recursion depth")
        ->check(CLI::Range(0, 1000));
    render->add_option("--seed", r.seed, "random seed, 0 to 2^64 - 1");
    render->add_option("--camera", r.camera,
                       "a glTF file's camera, by name (default: its first)");
    render->add_option("--memory-limit", r.memory_limit,
                       "largest film, texture or mesh to allocate, e.g. 4G (default: "
                       "half the physical memory)");
    render->add_option("--checkpoint", r.checkpoint,
                       "write the render's state to this file now and then, at the end, "
                       "and on SIGINT/SIGTERM (then exit with status 3)");
    render
        ->add_option("--checkpoint-every", r.checkpoint_every,
                     "seconds between checkpoints (default 60)")
        ->check(CLI::NonNegativeNumber);
    render->add_option("--frames", r.frames,
                       "render the frames FIRST..LAST of an animation (frame f at scene "
                       "time f * frame_time), each to its own file: the last run of '#' "
                       "in -o becomes the frame number, or it goes before the extension");
    render
        ->add_option("--frame-time", r.frame_time,
                     "scene time from one frame to the next (default: render.frame_time, "
                     "1)")
        ->check(CLI::PositiveNumber);
    render->add_option("--resume", r.resume,
                       "continue the render a checkpoint holds (and keep writing it)");
    render->add_flag("--broadcast-scene", r.broadcast_scene,
                     "under MPI: rank 0 reads the scene file and sends it to the others");
    render->add_flag("--progress", r.progress,
                     "show the progress bar even when standard error is not a terminal "
                     "(under mpirun)");
    render->add_flag("--quiet", r.quiet, "no progress or summary");
    render->add_flag("--stats", r.stats,
                     "print ray counts, rays per second and build time");
    std::string convert_in, convert_out, convert_camera;
    auto* convert = app.add_subcommand(
        "convert",
        "write a glTF file (.gltf, .glb), a pbrt-v4 file (.pbrt) or a Mitsuba 3 file "
        "(.xml) as a snell YAML scene that renders the same image");
    convert->add_option("IN", convert_in, "the glTF, pbrt or Mitsuba file")->required();
    convert->add_option("OUT", convert_out, "the YAML file to write")->required();
    convert->add_option("--camera", convert_camera,
                        "the glTF camera to keep, by name (default: its first)");
    std::string info_scene;
    bool info_list = false;
    auto* info =
        app.add_subcommand("info", "validate a scene and print its counts and bounds");
    info->add_option("SCENE", info_scene, "scene file");
    info->add_flag("--list", info_list,
                   "print the integrators, accelerators, object types and material types "
                   "this snell knows");
    // An unknown command, or a misspelt option, with the nearest known one.
    std::vector<std::string> commands = {"render", "info", "convert"};
    if (argc > 1 && argv[1][0] != '-' &&
        std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
        auto near = snell::nearest_name(argv[1], commands);
        return bad(std::string("unknown command '") + argv[1] + "'" +
                   (near ? " (did you mean '" + *near + "'?)" : "") +
                   "; the commands are render, info and convert (snell --help)");
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ExtrasError& e) {
        std::vector<std::string> known;
        for (const CLI::App* sub : {render, info, convert})
            for (const CLI::Option* opt : sub->get_options())
                for (const std::string& n : opt->get_lnames()) known.push_back("--" + n);
        for (int i = 1; i < argc; ++i) {
            std::string arg = argv[i];
            std::string name = arg.substr(0, arg.find('='));
            if (name.rfind("--", 0) == 0 &&
                std::find(known.begin(), known.end(), name) == known.end()) {
                auto near = snell::nearest_name(name, known);
                return bad("unknown option '" + name + "'" +
                           (near ? " (did you mean '" + *near + "'?)" : "") +
                           " (snell render --help lists them)");
            }
        }
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        if (*info && info_list) return cmd_list();
        if (*info && info_scene.empty())
            return bad("info: expected a SCENE file, or --list (snell info --help)");
        if (*info) return cmd_info(info_scene);
        if (*convert) return cmd_convert(convert_in, convert_out, convert_camera);
        if (!r.memory_limit.empty()) {
            auto bytes = snell::parse_memory_size(r.memory_limit);
            if (!bytes)
                return bad("--memory-limit: cannot read '" + r.memory_limit +
                           "' (expected a size such as 512M, 4G or 1.5GiB)");
            snell::set_memory_limit(*bytes);
        }
        if (r.scenes.size() > 1 && (!r.checkpoint.empty() || !r.resume.empty()))
            return bad("--checkpoint and --resume take one scene");
        if (r.scenes.size() <= 1)
            return cmd_render(r, r.scenes.empty() ? "" : r.scenes[0], r.out);
        // Several scenes: each to OUT/<its name>.png (OUT: a folder, made if missing),
        // every one attempted; the status is the worst of theirs.
        if (std::count(r.scenes.begin(), r.scenes.end(), "-") > 0)
            return bad("standard input (-) can be the only scene of a call");
        std::string dir = r.out.empty() ? "." : r.out;
        if (!snell::image_format_for(dir).empty())
            return bad(
                "with several scenes, -o names a folder (each image is the "
                "scene's name with .png), not the file '" +
                dir + "'");
        std::error_code ec;
        std::filesystem::create_directories(dir, ec);
        if (!std::filesystem::is_directory(dir))
            return bad("with several scenes, -o names a folder; '" + dir +
                       "' is not one" + (ec ? " (" + ec.message() + ")" : ""));
        int status = 0;
        for (const std::string& path : r.scenes) {
            int st;
            std::string out = (std::filesystem::path(dir) /
                               (std::filesystem::path(path).stem().string() + ".png"))
                                  .string();
            try {
                st = cmd_render(r, path, out);
            } catch (const snell::InputError& e) {
                std::cerr << e.what() << "\n";
                st = failed(2);
            } catch (const std::bad_alloc&) {
                st = bad("out of memory rendering " + path);
            } catch (const std::exception& e) {
                std::cerr << "snell: error: " << e.what() << "\n";
                st = failed(1);
            }
            status = std::max(status, st);
        }
        return status;
    } catch (const snell::InputError& e) {
        std::cerr << e.what() << "\n";
        return failed(2);
    } catch (const std::bad_alloc&) {
        std::cerr << "snell: error: out of memory (--memory-limit SIZE rejects images, "
                     "textures and meshes larger than SIZE before allocating them)\n";
        return failed(2);
    } catch (const std::exception& e) {
        std::cerr << "snell: error: " << e.what() << "\n";
        return failed(1);
    }
}
