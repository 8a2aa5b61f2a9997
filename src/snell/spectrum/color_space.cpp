#include "snell/spectrum/color_space.h"

#include <cmath>

namespace snell {

Mat3 Mat3::identity() {
    Mat3 r;
    for (int i = 0; i < 3; ++i) r.m[i][i] = 1;
    return r;
}

Mat3 Mat3::operator*(const Mat3& o) const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) r.m[i][j] += m[i][k] * o.m[k][j];
    return r;
}

Mat3 Mat3::inverse() const {
    const auto& a = m;
    double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    double s = 1 / det;
    Mat3 r;
    r.m[0][0] = c00 * s;
    r.m[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) * s;
    r.m[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) * s;
    r.m[1][0] = c01 * s;
    r.m[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) * s;
    r.m[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) * s;
    r.m[2][0] = c02 * s;
    r.m[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) * s;
    r.m[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) * s;
    return r;
}

bool Mat3::is_identity() const {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (m[i][j] != (i == j ? 1 : 0)) return false;
    return true;
}

namespace {
// ITU-R BT.709 / IEC 61966-2-1, ITU-R BT.2020, and ACES AP1 (SMPTE ST 2065-1's white).
constexpr ColorSpaceInfo kSpaces[] = {
    {ColorSpace::kSrgb,
     "srgb",
     {{0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}},
     {0.3127, 0.3290}},
    {ColorSpace::kRec2020,
     "rec2020",
     {{0.708, 0.292}, {0.170, 0.797}, {0.131, 0.046}},
     {0.3127, 0.3290}},
    {ColorSpace::kAcesCg,
     "acescg",
     {{0.713, 0.293}, {0.165, 0.830}, {0.128, 0.044}},
     {0.32168, 0.33767}},
};
}  // namespace

const ColorSpaceInfo& color_space_info(ColorSpace cs) {
    return kSpaces[static_cast<int>(cs)];
}

std::optional<ColorSpace> parse_color_space(std::string_view name) {
    for (const auto& s : kSpaces)
        if (name == s.name) return s.id;
    return std::nullopt;
}

std::string color_space_list() {
    std::string r;
    for (const auto& s : kSpaces) r += (r.empty() ? "" : ", ") + std::string(s.name);
    return r;
}

Color xy_to_xyz(double x, double y) { return {x / y, 1, (1 - x - y) / y}; }

Mat3 rgb_to_xyz(ColorSpace cs) {
    const ColorSpaceInfo& info = color_space_info(cs);
    Mat3 p;  // columns: the primaries' XYZ at Y = 1
    for (int j = 0; j < 3; ++j) {
        Color c = xy_to_xyz(info.primaries[j][0], info.primaries[j][1]);
        p.m[0][j] = c.r, p.m[1][j] = c.g, p.m[2][j] = c.b;
    }
    // Scale each primary so that RGB (1,1,1) is the white point.
    Color s = p.inverse() * xy_to_xyz(info.white[0], info.white[1]);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) p.m[i][j] *= s[j];
    return p;
}

Mat3 xyz_to_rgb(ColorSpace cs) { return rgb_to_xyz(cs).inverse(); }

Mat3 bradford(const Color& from_white, const Color& to_white) {
    Mat3 b;
    const double k[3][3] = {
        {0.8951, 0.2664, -0.1614}, {-0.7502, 1.7135, 0.0367}, {0.0389, -0.0685, 1.0296}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) b.m[i][j] = k[i][j];
    Color f = b * from_white, t = b * to_white;
    Mat3 d;
    for (int i = 0; i < 3; ++i) d.m[i][i] = t[i] / f[i];
    return b.inverse() * d * b;
}

Mat3 srgb_to(ColorSpace cs) {
    if (cs == ColorSpace::kSrgb) return Mat3::identity();
    const ColorSpaceInfo& src = color_space_info(ColorSpace::kSrgb);
    const ColorSpaceInfo& dst = color_space_info(cs);
    Mat3 adapt = Mat3::identity();
    if (src.white[0] != dst.white[0] || src.white[1] != dst.white[1])
        adapt = bradford(xy_to_xyz(src.white[0], src.white[1]),
                         xy_to_xyz(dst.white[0], dst.white[1]));
    return xyz_to_rgb(cs) * adapt * rgb_to_xyz(ColorSpace::kSrgb);
}

void convert_pixels(std::vector<Color>* pixels, std::string_view name) {
    auto cs = parse_color_space(name);
    if (!cs || *cs == ColorSpace::kSrgb) return;
    Mat3 m = srgb_to(*cs);
    for (Color& c : *pixels) c = m * c;
}

}  // namespace snell
