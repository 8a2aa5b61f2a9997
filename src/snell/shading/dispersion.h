// An index of refraction that depends on wavelength (the chapter's prism, 15.11-15.12):
// Sellmeier's equation n^2 = 1 + sum B_i l^2 / (l^2 - C_i) or Cauchy's n = A + B / l^2,
// with l in micrometres as the glass catalogues give them, and the named glasses of
// published fits. An RGB render uses n at the helium d line, 587.56 nm (the n_d of the
// catalogues); a spectral render uses n at the path's hero wavelength.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace snell {

struct Dispersion {
    enum class Law { kSellmeier, kCauchy, kTable } law = Law::kSellmeier;
    double c[6] = {};  // Sellmeier: B1 B2 B3 C1 C2 C3 (C in um^2); Cauchy: A, B (um^2)
    // kTable: (nm, n) pairs, nm increasing, interpolated linearly and held beyond the
    // ends (as pbrt-v4's tabulated indices).
    std::vector<double> table;
    double n(double nm) const;
    static constexpr double kLineD = 587.56;  // nm
    double n_d() const { return n(kLineD); }
};

// BK7, BaK1, SF11 (Schott's catalogue), fused silica (Malitson 1965), water (a Cauchy
// fit at 20 C), diamond (Peter 1923), and Schott's BAF10, FK51A, LASF9, SF5 and SF10 as
// pbrt-v4 tabulates them (its glass-* spectra): null for another name.
std::optional<Dispersion> named_glass(const std::string& name);
std::vector<std::string> glass_names();

// "" when n(lambda) is a real index >= 1 over 360-830 nm, else what is wrong.
std::string dispersion_problem(const Dispersion& d);

}  // namespace snell
