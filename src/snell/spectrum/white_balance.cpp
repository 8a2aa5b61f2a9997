#include "snell/spectrum/white_balance.h"

#include <charconv>

#include "snell/spectrum/spectrum.h"

namespace snell {

void daylight_xy(double t, double* x, double* y) {
    *x = *y = 0;
    if (!(t >= 4000 && t <= 25000)) return;
    double t2 = t * t, t3 = t2 * t;
    *x = t <= 7000 ? -4.6070e9 / t3 + 2.9678e6 / t2 + 0.09911e3 / t + 0.244063
                   : -2.0064e9 / t3 + 1.9018e6 / t2 + 0.24748e3 / t + 0.237040;
    *y = -3.0 * *x * *x + 2.870 * *x - 0.275;
}

std::optional<Mat3> white_balance_matrix(const std::string& spec, std::string* error) {
    if (spec.empty()) return Mat3::identity();
    Color white;  // the illuminant's XYZ at Y = 1
    double k = 0;
    const char* b = spec.data();
    const char* e = b + spec.size();
    if (auto [p, ec] = std::from_chars(b, e, k); ec == std::errc() && p == e) {
        double x, y;
        daylight_xy(k, &x, &y);
        if (x == 0) {
            *error = "a daylight temperature must be in [4000, 25000] kelvin, not '" +
                     spec + "' (for a warmer light, name it: 'blackbody T' or 'A')";
            return std::nullopt;
        }
        white = xy_to_xyz(x, y);
    } else {
        SpectrumPtr s = named_light_spectrum(spec, error);
        if (!s) return std::nullopt;
        Color xyz = spectrum_to_xyz(*s);
        white = xyz / xyz.g;
    }
    const ColorSpaceInfo& srgb = color_space_info(ColorSpace::kSrgb);
    Mat3 adapt = bradford(white, xy_to_xyz(srgb.white[0], srgb.white[1]));
    return xyz_to_rgb(ColorSpace::kSrgb) * adapt * rgb_to_xyz(ColorSpace::kSrgb);
}

}  // namespace snell
