// RGB colour spaces as primaries and a white point, and the matrices between them and
// CIE XYZ, derived from the chromaticities (SMPTE RP 177) rather than typed in.
// snell renders in linear sRGB (Rec. 709 primaries, D65): RGB inputs mean sRGB values,
// the film holds them, and render.color_space converts what is written.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "snell/math/color.h"

namespace snell {

struct Mat3 {
    double m[3][3] = {};
    static Mat3 identity();
    Color operator*(const Color& c) const {
        return {m[0][0] * c.r + m[0][1] * c.g + m[0][2] * c.b,
                m[1][0] * c.r + m[1][1] * c.g + m[1][2] * c.b,
                m[2][0] * c.r + m[2][1] * c.g + m[2][2] * c.b};
    }
    Mat3 operator*(const Mat3& o) const;
    Mat3 inverse() const;
    bool is_identity() const;
};

enum class ColorSpace { kSrgb, kRec2020, kAcesCg };

struct ColorSpaceInfo {
    ColorSpace id;
    const char* name;        // as render.color_space spells it
    double primaries[3][2];  // xy of red, green, blue
    double white[2];         // xy of the white point
};
const ColorSpaceInfo& color_space_info(ColorSpace cs);
std::optional<ColorSpace> parse_color_space(std::string_view name);
std::string color_space_list();  // "srgb, rec2020, acescg"

// XYZ of the chromaticity (x, y) at luminance Y = 1.
Color xy_to_xyz(double x, double y);
// RGB -> XYZ of a colour space (its white maps to its white point at Y = 1).
Mat3 rgb_to_xyz(ColorSpace cs);
Mat3 xyz_to_rgb(ColorSpace cs);
// Bradford chromatic adaptation from one white (XYZ) to another.
Mat3 bradford(const Color& from_white, const Color& to_white);
// Linear sRGB to linear `cs`, adapting D65 to the space's white where they differ
// (ACEScg's is near D60), as OpenColorIO's configurations do.
Mat3 srgb_to(ColorSpace cs);
// Converts linear sRGB pixels to `name` (one of color_space_list(); "srgb" leaves them).
void convert_pixels(std::vector<Color>* pixels, std::string_view name);

}  // namespace snell
