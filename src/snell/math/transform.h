// Affine transforms with their cached inverse (15.24): points and vectors go through the
// matrix, normals through the inverse transpose. Named by frames, as in
// `world_from_object`, so that the direction of a transform reads at the call site.
#pragma once

#include <array>
#include <optional>

#include "snell/math/bounds.h"
#include "snell/math/ray.h"
#include "snell/math/vector.h"

namespace snell {

struct Matrix4 {
    std::array<std::array<Real, 4>, 4> m{};  // row-major, acts on column vectors
    static Matrix4 identity();
    Matrix4 operator*(const Matrix4& b) const;
    bool operator==(const Matrix4&) const = default;
    Matrix4 transposed() const;
    // The inverse, or nothing when the matrix is singular (or not finite).
    std::optional<Matrix4> inverse() const;
};

class Transform {
  public:
    Transform() : m_(Matrix4::identity()), inv_(Matrix4::identity()) {}
    Transform(const Matrix4& m, const Matrix4& inv) : m_(m), inv_(inv) {}
    // Nothing when m is singular.
    static std::optional<Transform> from_matrix(const Matrix4& m);
    static Transform translate(const Vector3& d);
    static Transform scale(Real sx, Real sy, Real sz);
    // Right-hand rule about a unit axis: rotate(y, 90 deg) takes +x to -z.
    static Transform rotate(Real degrees, const Vector3& axis);

    const Matrix4& matrix() const { return m_; }
    const Matrix4& inverse_matrix() const { return inv_; }
    Transform inverse() const { return {inv_, m_}; }
    bool is_identity() const { return m_ == Matrix4::identity(); }
    // (*this)(other(x)): `other` acts first.
    Transform operator*(const Transform& other) const {
        return {m_ * other.m_, other.inv_ * inv_};
    }

    Point3 operator()(const Point3& p) const {
        const auto& a = m_.m;
        return {a[0][0] * p.x + a[0][1] * p.y + a[0][2] * p.z + a[0][3],
                a[1][0] * p.x + a[1][1] * p.y + a[1][2] * p.z + a[1][3],
                a[2][0] * p.x + a[2][1] * p.y + a[2][2] * p.z + a[2][3]};
    }
    Vector3 operator()(const Vector3& v) const {
        const auto& a = m_.m;
        return {a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z,
                a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
                a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z};
    }
    // Normals transform by the inverse transpose; the result is not renormalized.
    Normal3 operator()(const Normal3& n) const {
        const auto& a = inv_.m;
        return {a[0][0] * n.x + a[1][0] * n.y + a[2][0] * n.z,
                a[0][1] * n.x + a[1][1] * n.y + a[2][1] * n.z,
                a[0][2] * n.x + a[1][2] * n.y + a[2][2] * n.z};
    }
    // The direction is not renormalized, so ray parameters t agree in both frames.
    Ray operator()(const Ray& r) const {
        Ray out = r;
        out.origin = (*this)(r.origin);
        out.direction = (*this)(r.direction);
        return out;
    }
    Bounds3 operator()(const Bounds3& b) const;

  private:
    Matrix4 m_, inv_;
};

// Whether the linear part of m keeps angles between directions (a rotation, possibly
// with a reflection and a uniform scale), to a relative 1e-6.
bool keeps_angles(const Matrix4& m);

}  // namespace snell
