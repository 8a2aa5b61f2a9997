#include "snell/math/transform.h"

#include <cmath>

namespace snell {

Matrix4 Matrix4::identity() {
    Matrix4 r;
    for (int i = 0; i < 4; ++i) r.m[i][i] = 1;
    return r;
}

Matrix4 Matrix4::operator*(const Matrix4& b) const {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            Real s = 0;
            for (int k = 0; k < 4; ++k) s += m[i][k] * b.m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

Matrix4 Matrix4::transposed() const {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = m[j][i];
    return r;
}

// Gauss-Jordan elimination with partial pivoting.
std::optional<Matrix4> Matrix4::inverse() const {
    std::array<std::array<Real, 8>, 4> a{};
    Real scale = 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            if (!std::isfinite(m[i][j])) return std::nullopt;
            a[i][j] = m[i][j];
            a[i][j + 4] = i == j ? 1 : 0;
            scale = std::max(scale, std::abs(m[i][j]));
        }
    if (scale == 0) return std::nullopt;
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
        if (std::abs(a[piv][c]) <= 1e-14 * scale) return std::nullopt;
        std::swap(a[c], a[piv]);
        Real inv = 1 / a[c][c];
        for (int j = 0; j < 8; ++j) a[c][j] *= inv;
        for (int r = 0; r < 4; ++r) {
            if (r == c || a[r][c] == 0) continue;
            Real f = a[r][c];
            for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
        }
    }
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = a[i][j + 4];
    return r;
}

std::optional<Transform> Transform::from_matrix(const Matrix4& m) {
    auto inv = m.inverse();
    if (!inv) return std::nullopt;
    return Transform(m, *inv);
}

Transform Transform::translate(const Vector3& d) {
    Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
    for (int i = 0; i < 3; ++i) {
        m.m[i][3] = d[i];
        inv.m[i][3] = -d[i];
    }
    return {m, inv};
}

Transform Transform::scale(Real sx, Real sy, Real sz) {
    Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
    m.m[0][0] = sx, m.m[1][1] = sy, m.m[2][2] = sz;
    inv.m[0][0] = 1 / sx, inv.m[1][1] = 1 / sy, inv.m[2][2] = 1 / sz;
    return {m, inv};
}

// Rodrigues' rotation formula; the inverse of a rotation is its transpose.
Transform Transform::rotate(Real degrees, const Vector3& axis) {
    Vector3 a = normalize(axis);
    Real s = std::sin(radians(degrees)), c = std::cos(radians(degrees));
    Matrix4 m = Matrix4::identity();
    m.m[0][0] = a.x * a.x + (1 - a.x * a.x) * c;
    m.m[0][1] = a.x * a.y * (1 - c) - a.z * s;
    m.m[0][2] = a.x * a.z * (1 - c) + a.y * s;
    m.m[1][0] = a.x * a.y * (1 - c) + a.z * s;
    m.m[1][1] = a.y * a.y + (1 - a.y * a.y) * c;
    m.m[1][2] = a.y * a.z * (1 - c) - a.x * s;
    m.m[2][0] = a.x * a.z * (1 - c) - a.y * s;
    m.m[2][1] = a.y * a.z * (1 - c) + a.x * s;
    m.m[2][2] = a.z * a.z + (1 - a.z * a.z) * c;
    return {m, m.transposed()};
}

Bounds3 Transform::operator()(const Bounds3& b) const {
    if (b.empty()) return b;
    Bounds3 r;
    for (int i = 0; i < 8; ++i)
        r.extend((*this)(Point3(b[i & 1].x, b[(i >> 1) & 1].y, b[(i >> 2) & 1].z)));
    return r;
}

bool keeps_angles(const Matrix4& m) {
    const auto& r = m.m;
    Vector3 a(r[0][0], r[1][0], r[2][0]), b(r[0][1], r[1][1], r[2][1]),
        c(r[0][2], r[1][2], r[2][2]);
    double s = length(a), tol = 1e-6 * s * s;
    return s > 0 && std::abs(dot(a, b)) <= tol && std::abs(dot(b, c)) <= tol &&
           std::abs(dot(a, c)) <= tol && std::abs(length(b) - s) <= 1e-6 * s &&
           std::abs(length(c) - s) <= 1e-6 * s;
}

}  // namespace snell
