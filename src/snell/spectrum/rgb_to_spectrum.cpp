#include "snell/spectrum/rgb_to_spectrum.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>

// The table, as the generator wrote it: kRgbTableRes floats of the z grid, then
// coefficients [3 channels][z][y][x][3], each a float.
#ifndef SNELL_RGB2SPEC_BIN
#error "SNELL_RGB2SPEC_BIN names the generated table"
#endif
asm(".section .rodata\n"
    ".balign 16\n"
    ".global snell_rgb2spec_begin\n"
    ".hidden snell_rgb2spec_begin\n"
    "snell_rgb2spec_begin:\n"
    ".incbin \"" SNELL_RGB2SPEC_BIN
    "\"\n"
    ".global snell_rgb2spec_end\n"
    ".hidden snell_rgb2spec_end\n"
    "snell_rgb2spec_end:\n"
    ".previous\n");
extern "C" const float snell_rgb2spec_begin[];
extern "C" const float snell_rgb2spec_end[];

namespace snell {
namespace {

constexpr int kRes = kRgbTableRes;

const float* table() {
    static const float* t = [] {
        size_t n = static_cast<size_t>(snell_rgb2spec_end - snell_rgb2spec_begin);
        size_t expected = kRes + size_t{3} * kRes * kRes * kRes * 3;
        if (n != expected) {
            std::fprintf(stderr,
                         "snell: the RGB-to-spectrum table has %zu values, not %zu\n", n,
                         expected);
            std::abort();
        }
        return snell_rgb2spec_begin;
    }();
    return t;
}

}  // namespace

SigmoidPolynomial rgb_to_spectrum(const Color& in) {
    // NaN (from a broken texel) reads as 0; the rest is clamped to a reflectance.
    auto clamp01 = [](double v) { return v > 0 ? std::min(v, 1.0) : 0.0; };
    Color rgb(clamp01(in.r), clamp01(in.g), clamp01(in.b));
    if (rgb.r == rgb.g && rgb.g == rgb.b) {
        double v = rgb.r;  // S(c2) = v
        double c2 = v <= 0   ? -std::numeric_limits<double>::infinity()
                    : v >= 1 ? std::numeric_limits<double>::infinity()
                             : (v - 0.5) / std::sqrt(v * (1 - v));
        return {0, 0, c2};
    }
    int l = rgb.r > rgb.g ? (rgb.r > rgb.b ? 0 : 2) : (rgb.g > rgb.b ? 1 : 2);
    double z = rgb[l];
    double x = rgb[(l + 1) % 3] / z * (kRes - 1), y = rgb[(l + 2) % 3] / z * (kRes - 1);
    int xi = std::min(static_cast<int>(x), kRes - 2);
    int yi = std::min(static_cast<int>(y), kRes - 2);
    const float* t = table();
    const float* zs = t;
    int zi =
        static_cast<int>(std::upper_bound(zs, zs + kRes, static_cast<float>(z)) - zs) - 1;
    zi = std::clamp(zi, 0, kRes - 2);
    double dx = x - xi, dy = y - yi, dz = (z - zs[zi]) / (zs[zi + 1] - zs[zi]);
    const float* c = t + kRes;
    auto at = [&](int zz, int yy, int xx, int k) {
        return static_cast<double>(
            c[((((static_cast<size_t>(l) * kRes + zz) * kRes + yy) * kRes + xx) * 3) +
              k]);
    };
    double r[3];
    for (int k = 0; k < 3; ++k) {
        auto lerp = [](double f, double a, double b) { return a + f * (b - a); };
        r[k] = lerp(
            dz,
            lerp(dy, lerp(dx, at(zi, yi, xi, k), at(zi, yi, xi + 1, k)),
                 lerp(dx, at(zi, yi + 1, xi, k), at(zi, yi + 1, xi + 1, k))),
            lerp(dy, lerp(dx, at(zi + 1, yi, xi, k), at(zi + 1, yi, xi + 1, k)),
                 lerp(dx, at(zi + 1, yi + 1, xi, k), at(zi + 1, yi + 1, xi + 1, k))));
    }
    return {r[0], r[1], r[2]};
}

RgbSpectrum rgb_unbounded(const Color& rgb) {
    double m = std::max({rgb.r, rgb.g, rgb.b});
    if (!(m > 0) || !std::isfinite(m)) return {};
    double scale = 2 * m;
    return {rgb_to_spectrum(rgb / scale), scale};
}

}  // namespace snell
