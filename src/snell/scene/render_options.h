// One value with every render setting: filled from the scene's `render` and `image`
// blocks, then overridden by the command line, and passed explicitly.
#pragma once

#include <cstdint>
#include <string>

#include "snell/math/color.h"

namespace snell {

// A crop window (pbrt-v4's cropwindow and pixelbounds, Mitsuba's crop): only the
// pixels [x0, x1) x [y0, y1) of a full_width x full_height image are rendered, and the
// image written is theirs.
struct CropWindow {
    int full_width = 0, full_height = 0;  // 0: no crop
    int x0 = 0, y0 = 0;                   // the first pixel rendered
    bool active() const { return full_width > 0; }
};

struct RenderOptions {
    int width = 640, height = 480;  // the image rendered: the crop's size when cropped
    CropWindow crop;
    std::string integrator = "whitted";
    int max_depth = 5;  // primary ray = depth 0
    double min_strength = 0.01;
    std::string accelerator = "bvh";
    Color background{0};
    Color ambient{0};
    int samples = 1;
    uint64_t seed = 0;
    double shadow_cutoff = 0.02;
    int threads = 0;        // 0: every core
    double frame_time = 1;  // scene time from one frame of an animation to the next
    // Light transport and sampling (docs/scene-format.md, "render").
    std::string sampler;  // "": the integrator's default
    std::string filter = "box";
    double filter_radius = 0;  // 0: the filter's default
    double clamp = 0;          // > 0: a sample's largest channel is scaled down to this
    std::string light_sampler = "bvh";
    int rr_depth = 3;  // Russian roulette from this depth on (camera hit = 0)
    // sppm: photons per iteration (0: one per pixel) and the initial gather radius in
    // scene units (0: 1/200 of the scene's bounding-box diagonal).
    int64_t photons = 0;
    double photon_radius = 0;
    // How direct light is estimated: "mis" (both and multiple importance sampling),
    // "light" (light samples only), "bsdf" (BSDF samples only, delta lights excepted):
    // the three estimators of Veach's thesis, for teaching and for tests.
    std::string strategy = "mis";
    // Shadow rays from smooth (normal-interpolated) triangles start on the curved
    // surface the vertex normals describe, not on the flat triangle (Hanika 2021,
    // "Hacking the shadow terminator"): the shadow line of a coarse smooth mesh is then
    // smooth instead of stair-stepped. "none": the flat triangle, as before.
    bool terminator_offset = true;
    // path and volpath: pbrt-v4's path regularization (MaterialContext::regularize)
    // after the first non-specular bounce.
    bool regularize = false;
    // Adaptive antialiasing for the Whitted integrator (Whitted 1980; POV-Ray's +A with
    // its recursive method): each pixel's four corners are traced, and a square whose
    // corners differ by more than `antialias_threshold` (in any channel, display values
    // clamped to [0, 1]) is split into four, down to `antialias_depth` levels. Depth 0:
    // off, render.samples sample each pixel as usual.
    int antialias_depth = 0;
    double antialias_threshold = 0.1;
    // What 8-bit outputs show (image/tonemap.h): exposure in stops, then a tone curve.
    double exposure = 0;
    std::string tonemap = "clamp";
    // Spectral transport (spectrum/wavelengths.h): paths carry radiance at hero-sampled
    // wavelengths instead of RGB. On by default where a material or light is spectral
    // (a dispersive glass, a light's `spectrum`).
    bool spectral = false;
    // The colour space written images are in: "srgb" (the renderer's own, linear Rec.
    // 709), "rec2020" or "acescg" (spectrum/color_space.h).
    std::string color_space = "srgb";
    // render.white_balance (spectrum/white_balance.h): the illuminant the image is
    // balanced for, as written ("" for none): kelvin on the daylight locus, or a light
    // spectrum's name.
    std::string white_balance;
};

// Largest image the renderer accepts (pixels), checked before anything is allocated.
constexpr int64_t kMaxPixels = int64_t(1) << 28;
constexpr int kMaxImageSide = 1 << 16;

}  // namespace snell
