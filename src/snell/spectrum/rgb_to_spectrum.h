// RGB to spectrum (Jakob and Hanika 2019, as pbrt-v4's RGBToSpectrumTable): a table of
// sigmoid fits over linear sRGB, indexed by which channel is largest, that channel's
// value z (on a grid that is denser near 0 and 1), and the other two divided by it;
// looked up with trilinear interpolation of the coefficients. Made at build time by
// tools/rgb2spec_gen.cpp and compiled into the library.
#pragma once

#include "snell/math/color.h"
#include "snell/spectrum/sigmoid_fit.h"

namespace snell {

constexpr int kRgbTableRes = 64;

// The table's z grid: smoothstep(smoothstep(k / (res - 1))).
inline double rgb_table_z(int k) {
    auto smoothstep = [](double x) { return x * x * (3 - 2 * x); };
    return smoothstep(smoothstep(static_cast<double>(k) / (kRgbTableRes - 1)));
}

// The reflectance spectrum whose colour under D65 is `rgb` (each channel clamped to
// [0, 1]); a grey gives its constant exactly.
SigmoidPolynomial rgb_to_spectrum(const Color& rgb);

// Uplifted spectra as pbrt-v4 defines them for values that are not reflectances:
// unbounded (an index, an absorption coefficient: scale * S(rgb / scale) with scale =
// 2 max(rgb)), and illuminant (the same times D65 of luminance 1, so that RGB white
// light is D65 and renders white).
struct RgbSpectrum {
    SigmoidPolynomial s;
    double scale = 0;
    double operator()(double nm) const { return scale * s(nm); }
};
RgbSpectrum rgb_unbounded(const Color& rgb);

}  // namespace snell
