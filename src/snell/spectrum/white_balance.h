// render.white_balance: the picture as an eye (or a camera) adapted to the scene's
// illuminant sees it, as pbrt-v4's film `whitebalance` and Cycles' white balance do. A
// white surface under that illuminant comes out white: its chromaticity is mapped to
// D65, sRGB's white, by Bradford's von Kries adaptation in cone-like space; every other
// colour moves with it. The film keeps what arrived; the balance applies to the image.
#pragma once

#include <optional>
#include <string>

#include "snell/spectrum/color_space.h"

namespace snell {

// CIE xy of the daylight illuminant D at a correlated colour temperature (CIE 015,
// defined over 4000-25000 K); (0, 0) outside it.
void daylight_xy(double kelvin, double* x, double* y);

// The linear sRGB matrix for render.white_balance's value: a number is a temperature in
// kelvin on the daylight locus (4000-25000, as pbrt-v4's `whitebalance`); a name is one
// of the light spectra (a CIE illuminant such as "A" or "F11", or "blackbody T"). "" is
// no balance (the identity). Null, with the reason in *error, for anything else.
std::optional<Mat3> white_balance_matrix(const std::string& spec, std::string* error);

}  // namespace snell
