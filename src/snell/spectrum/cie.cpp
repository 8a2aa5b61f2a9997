#include "snell/spectrum/cie.h"

namespace snell {

const SpectralTable* cie_illuminant(std::string_view name) {
    for (const auto& [n, t] : cie_tables().illuminants)
        if (n == name) return &t;
    return nullptr;
}

double cie_y_integral() {
    // The tables' own trapezoid sum at their 5 nm spacing, which is what a linear
    // interpolation of them integrates to exactly.
    static const double integral = [] {
        const SpectralTable& y = cie_tables().y;
        double step = (y.end - y.start) / (y.bands - 1), sum = 0;
        for (int i = 0; i < y.bands; ++i)
            sum += y.values[i] * (i == 0 || i == y.bands - 1 ? 0.5 : 1.0);
        return sum * step;
    }();
    return integral;
}

}  // namespace snell
