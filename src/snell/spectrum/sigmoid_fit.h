// Jakob and Hanika 2019, "A Low-Dimensional Function Space for Efficient Spectral
// Upsampling": a reflectance spectrum s(lambda) = S(c0 t^2 + c1 t + c2), with S the
// sigmoid 1/2 + x / (2 sqrt(1 + x^2)) and t the wavelength mapped to [0, 1] over
// 360-830 nm, whose colour under D65 is a given linear sRGB. The three coefficients are
// found by Gauss-Newton on the linear RGB residual; the table of rgb_to_spectrum.h is
// made of such fits (tools/rgb2spec_gen.cpp, at build time).
#pragma once

#include <array>
#include <cmath>

#include "snell/math/color.h"

namespace snell {

inline double sigmoid(double x) {
    if (std::isinf(x)) return x > 0 ? 1 : 0;
    return 0.5 + x / (2 * std::sqrt(1 + x * x));
}

// A fitted spectrum, its coefficients converted to act on the wavelength in nm.
struct SigmoidPolynomial {
    double c0 = 0, c1 = 0, c2 = 0;
    double operator()(double nm) const { return sigmoid((c0 * nm + c1) * nm + c2); }
};

// Coefficients over the normalized wavelength t = (nm - 360) / 470.
using SigmoidCoefficients = std::array<double, 3>;
SigmoidPolynomial to_nm(const SigmoidCoefficients& c);

struct SigmoidFit {
    SigmoidCoefficients c;
    double residual;  // |RGB error| of the fitted spectrum
};
// Fits `rgb` (each channel in [0, 1]) starting from `start` (zero: grey 0.5).
SigmoidFit fit_sigmoid(const Color& rgb, const SigmoidCoefficients& start);

// The linear sRGB of the reflectance `c` under D65 of luminance 1, by the same
// quadrature the fit uses.
Color sigmoid_rgb(const SigmoidCoefficients& c);

}  // namespace snell
