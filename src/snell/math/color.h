// Linear RGB radiance and reflectance triples.
#pragma once

#include <algorithm>
#include <cmath>

namespace snell {

struct Color {
    double r = 0, g = 0, b = 0;
    constexpr Color() = default;
    constexpr explicit Color(double s) : r(s), g(s), b(s) {}
    constexpr Color(double r_, double g_, double b_) : r(r_), g(g_), b(b_) {}
    constexpr double operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
    constexpr double& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
    constexpr Color operator+(const Color& c) const {
        return {r + c.r, g + c.g, b + c.b};
    }
    constexpr Color operator-(const Color& c) const {
        return {r - c.r, g - c.g, b - c.b};
    }
    constexpr Color operator*(const Color& c) const {
        return {r * c.r, g * c.g, b * c.b};
    }
    constexpr Color operator*(double s) const { return {r * s, g * s, b * s}; }
    constexpr Color operator/(double s) const { return {r / s, g / s, b / s}; }
    Color& operator+=(const Color& c) { return *this = *this + c; }
    Color& operator*=(const Color& c) { return *this = *this * c; }
    Color& operator*=(double s) { return *this = *this * s; }
    constexpr bool operator==(const Color&) const = default;
    constexpr double max_component() const { return std::max({r, g, b}); }
    constexpr double average() const { return (r + g + b) / 3; }
    // Relative luminance Y of linear sRGB (Rec. 709 primaries, D65).
    constexpr double luminance() const { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }
    constexpr bool is_black() const { return r == 0 && g == 0 && b == 0; }
};
constexpr Color operator*(double s, const Color& c) { return c * s; }

// exp(-a * d) per channel; a zero coefficient gives exactly 1, even over an infinite
// distance (0 * inf would otherwise be NaN).
inline Color beer_lambert(const Color& a, double d) {
    auto f = [d](double k) { return k == 0 ? 1.0 : std::exp(-k * d); };
    return {f(a.r), f(a.g), f(a.b)};
}

}  // namespace snell
