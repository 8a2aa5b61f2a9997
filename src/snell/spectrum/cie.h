// The CIE's tabulated data: the 1931 standard observer's colour-matching functions
// x-bar, y-bar, z-bar (2 degrees, 360-830 nm in 5 nm steps) and the standard
// illuminants A, D50, D65, E and F1-F12, read at build time from Debian's colord-data.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace snell {

// Values at `bands` equally spaced wavelengths from start to end (nm), linearly
// interpolated between them and zero outside.
struct SpectralTable {
    double start, end;
    int bands;
    const double* values;
    double operator()(double nm) const {
        if (!(nm >= start && nm <= end)) return 0;
        double x = (nm - start) / (end - start) * (bands - 1);
        int i = static_cast<int>(x);
        if (i >= bands - 1) return values[bands - 1];
        double f = x - i;
        return values[i] * (1 - f) + values[i + 1] * f;
    }
};

struct CieTables {
    SpectralTable x, y, z;
    std::vector<std::pair<std::string, SpectralTable>> illuminants;
};
const CieTables& cie_tables();

// A standard illuminant by its CIE name ("D65", "A", "F11", ...), or null.
const SpectralTable* cie_illuminant(std::string_view name);

// The integral of y-bar over 360-830 nm: the Y of the constant spectrum 1, by which
// every XYZ snell computes is divided (so that Y of a unit reflector under a light of
// luminance 1 is 1).
double cie_y_integral();

}  // namespace snell
