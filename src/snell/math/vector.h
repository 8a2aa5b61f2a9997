// Vector3, Point3 and Normal3: distinct types for directions, positions and surface
// normals, so that transforming one as another is a compile error (pbrt's convention).
// All geometry is computed in double precision: it keeps secondary-ray offsets tiny
// relative to the scene at any scale.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace snell {

using Real = double;

struct Vector3 {
    Real x = 0, y = 0, z = 0;
    constexpr Vector3() = default;
    constexpr Vector3(Real x_, Real y_, Real z_) : x(x_), y(y_), z(z_) {}
    constexpr Real operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    Real& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr Vector3 operator+(const Vector3& b) const {
        return {x + b.x, y + b.y, z + b.z};
    }
    constexpr Vector3 operator-(const Vector3& b) const {
        return {x - b.x, y - b.y, z - b.z};
    }
    constexpr Vector3 operator-() const { return {-x, -y, -z}; }
    constexpr Vector3 operator*(Real s) const { return {x * s, y * s, z * s}; }
    constexpr Vector3 operator/(Real s) const { return {x / s, y / s, z / s}; }
    Vector3& operator+=(const Vector3& b) { return *this = *this + b; }
    Vector3& operator-=(const Vector3& b) { return *this = *this - b; }
    Vector3& operator*=(Real s) { return *this = *this * s; }
    constexpr bool operator==(const Vector3&) const = default;
};
constexpr Vector3 operator*(Real s, const Vector3& v) { return v * s; }

struct Normal3 {
    Real x = 0, y = 0, z = 0;
    constexpr Normal3() = default;
    constexpr Normal3(Real x_, Real y_, Real z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit Normal3(const Vector3& v) : x(v.x), y(v.y), z(v.z) {}
    constexpr explicit operator Vector3() const { return {x, y, z}; }
    constexpr Real operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr Normal3 operator-() const { return {-x, -y, -z}; }
    constexpr Normal3 operator+(const Normal3& b) const {
        return {x + b.x, y + b.y, z + b.z};
    }
    constexpr Normal3 operator*(Real s) const { return {x * s, y * s, z * s}; }
    constexpr bool operator==(const Normal3&) const = default;
};
constexpr Normal3 operator*(Real s, const Normal3& n) { return n * s; }

struct Point3 {
    Real x = 0, y = 0, z = 0;
    constexpr Point3() = default;
    constexpr Point3(Real x_, Real y_, Real z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit Point3(const Vector3& v) : x(v.x), y(v.y), z(v.z) {}
    constexpr Real operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    Real& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr Point3 operator+(const Vector3& v) const {
        return {x + v.x, y + v.y, z + v.z};
    }
    constexpr Point3 operator-(const Vector3& v) const {
        return {x - v.x, y - v.y, z - v.z};
    }
    constexpr Vector3 operator-(const Point3& p) const {
        return {x - p.x, y - p.y, z - p.z};
    }
    Point3& operator+=(const Vector3& v) { return *this = *this + v; }
    constexpr bool operator==(const Point3&) const = default;
};

struct Point2 {
    Real x = 0, y = 0;
};

// Dot products: every pairing of vector and normal, never of points.
template <typename A, typename B>
constexpr Real dot(const A& a, const B& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <typename A, typename B>
constexpr Real absdot(const A& a, const B& b) {
    return std::abs(dot(a, b));
}
constexpr Vector3 cross(const Vector3& a, const Vector3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <typename V>
Real length_squared(const V& v) {
    return v.x * v.x + v.y * v.y + v.z * v.z;
}
template <typename V>
Real length(const V& v) {
    return std::sqrt(length_squared(v));
}
template <typename V>
V normalize(const V& v) {
    return v * (1 / length(v));
}
inline Real distance(const Point3& a, const Point3& b) { return length(a - b); }
template <typename V>
Real max_abs_component(const V& v) {
    return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}
// The normal turned to the side of v (dot(result, v) >= 0).
inline Normal3 face_forward(const Normal3& n, const Vector3& v) {
    return dot(n, v) < 0 ? -n : n;
}
inline Point3 min(const Point3& a, const Point3& b) {
    return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Point3 max(const Point3& a, const Point3& b) {
    return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline bool is_finite(const Vector3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline bool is_finite(const Point3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// An orthonormal basis around a unit vector (Duff et al. 2017, "Building an orthonormal
// basis, revisited").
inline void coordinate_system(const Vector3& n, Vector3* t, Vector3* b) {
    Real sign = std::copysign(Real(1), n.z);
    Real a = -1 / (sign + n.z);
    Real bb = n.x * n.y * a;
    *t = {1 + sign * n.x * n.x * a, sign * bb, -sign * n.x};
    *b = {bb, sign + n.y * n.y * a, -n.y};
}

constexpr Real kPi = 3.14159265358979323846;
constexpr Real radians(Real deg) { return deg * (kPi / 180); }

// A pixel of an image: column x from the left, row y from the top.
struct Pixel {
    int x = 0, y = 0;
};

}  // namespace snell
