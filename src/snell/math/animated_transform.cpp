#include "snell/math/animated_transform.h"

#include <algorithm>
#include <cmath>

namespace snell {
namespace {

using M3 = std::array<std::array<Real, 3>, 3>;

M3 mul(const M3& a, const M3& b) {
    M3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
    return r;
}

M3 transpose(const M3& a) {
    M3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[i][j] = a[j][i];
    return r;
}

Real det(const M3& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

M3 inverse(const M3& m) {
    Real d = det(m);
    M3 r{};
    r[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / d;
    r[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / d;
    r[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / d;
    r[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / d;
    r[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / d;
    r[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / d;
    r[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / d;
    r[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / d;
    r[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / d;
    return r;
}

// The rotation matrix of a unit quaternion, and back (Shepperd's method).
M3 to_matrix(const Quaternion& q) {
    Real w = q.w, x = q.x, y = q.y, z = q.z;
    M3 m{};
    m[0][0] = 1 - 2 * (y * y + z * z);
    m[0][1] = 2 * (x * y - w * z);
    m[0][2] = 2 * (x * z + w * y);
    m[1][0] = 2 * (x * y + w * z);
    m[1][1] = 1 - 2 * (x * x + z * z);
    m[1][2] = 2 * (y * z - w * x);
    m[2][0] = 2 * (x * z - w * y);
    m[2][1] = 2 * (y * z + w * x);
    m[2][2] = 1 - 2 * (x * x + y * y);
    return m;
}

Quaternion from_matrix(const M3& m) {
    Quaternion q;
    Real tr = m[0][0] + m[1][1] + m[2][2];
    if (tr > 0) {
        Real s = std::sqrt(tr + 1) * 2;
        q.w = s / 4;
        q.x = (m[2][1] - m[1][2]) / s;
        q.y = (m[0][2] - m[2][0]) / s;
        q.z = (m[1][0] - m[0][1]) / s;
    } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
        Real s = std::sqrt(1 + m[0][0] - m[1][1] - m[2][2]) * 2;
        q.w = (m[2][1] - m[1][2]) / s;
        q.x = s / 4;
        q.y = (m[0][1] + m[1][0]) / s;
        q.z = (m[0][2] + m[2][0]) / s;
    } else if (m[1][1] > m[2][2]) {
        Real s = std::sqrt(1 + m[1][1] - m[0][0] - m[2][2]) * 2;
        q.w = (m[0][2] - m[2][0]) / s;
        q.x = (m[0][1] + m[1][0]) / s;
        q.y = s / 4;
        q.z = (m[1][2] + m[2][1]) / s;
    } else {
        Real s = std::sqrt(1 + m[2][2] - m[0][0] - m[1][1]) * 2;
        q.w = (m[1][0] - m[0][1]) / s;
        q.x = (m[0][2] + m[2][0]) / s;
        q.y = (m[1][2] + m[2][1]) / s;
        q.z = s / 4;
    }
    Real n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    return {q.w / n, q.x / n, q.y / n, q.z / n};
}

Quaternion slerp(Real t, const Quaternion& a, Quaternion b) {
    Real c = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
    if (c < 0) {  // the shorter way round
        b = {-b.w, -b.x, -b.y, -b.z};
        c = -c;
    }
    Real wa, wb;
    if (c > 0.9995) {  // nearly parallel: lerp, renormalized below
        wa = 1 - t;
        wb = t;
    } else {
        Real theta = std::acos(std::clamp(c, Real(-1), Real(1)));
        Real s = std::sin(theta);
        wa = std::sin((1 - t) * theta) / s;
        wb = std::sin(t * theta) / s;
    }
    Quaternion q{wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y,
                 wa * a.z + wb * b.z};
    Real n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    return {q.w / n, q.x / n, q.y / n, q.z / n};
}

}  // namespace

AnimatedTransform::Parts AnimatedTransform::decompose(const Matrix4& m) {
    Parts p;
    p.t = {m.m[0][3], m.m[1][3], m.m[2][3]};
    M3 a{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a[i][j] = m.m[i][j];
    // Polar decomposition by averaging with the inverse transpose until it settles.
    M3 r = a;
    for (int it = 0; it < 100; ++it) {
        M3 rit = transpose(inverse(r));
        Real change = 0;
        M3 next{};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                next[i][j] = (r[i][j] + rit[i][j]) / 2;
                change = std::max(change, std::abs(next[i][j] - r[i][j]));
            }
        r = next;
        if (change < 1e-15) break;
    }
    // A mirroring map: keep the rotation proper and put the reflection in the stretch.
    if (det(r) < 0)
        for (auto& row : r)
            for (Real& v : row) v = -v;
    p.r = from_matrix(r);
    p.s = mul(transpose(to_matrix(p.r)), a);  // S = R^T M
    return p;
}

Matrix4 AnimatedTransform::compose(const Parts& p) {
    M3 a = mul(to_matrix(p.r), p.s);
    Matrix4 m = Matrix4::identity();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m.m[i][j] = a[i][j];
        m.m[i][3] = p.t[i];
    }
    return m;
}

AnimatedTransform::AnimatedTransform(std::vector<Keyframe> keys)
    : keys_(std::move(keys)) {
    for (const Keyframe& k : keys_) parts_.push_back(decompose(k.transform.matrix()));
}

Transform AnimatedTransform::at(Real t) const {
    if (keys_.size() == 1 || t <= keys_.front().time) return keys_.front().transform;
    if (t >= keys_.back().time) return keys_.back().transform;
    size_t i = 1;
    while (keys_[i].time < t) ++i;
    Real u = (t - keys_[i - 1].time) / (keys_[i].time - keys_[i - 1].time);
    const Parts &a = parts_[i - 1], &b = parts_[i];
    Parts p;
    p.t = a.t * (1 - u) + b.t * u;
    p.r = slerp(u, a.r, b.r);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) p.s[r][c] = a.s[r][c] * (1 - u) + b.s[r][c] * u;
    Matrix4 m = compose(p);
    auto tr = Transform::from_matrix(m);
    return tr ? *tr : keys_[i].transform;
}

Bounds3 AnimatedTransform::motion_bounds(const Bounds3& b) const {
    if (b.empty() || !b.is_finite()) return b;
    if (!moving()) return keys_[0].transform(b);
    // The corners' images at many instants: the box of the images bounds the moving
    // parallelepiped at those instants, and every corner's path between two instants
    // stays within a step's chord of the nearer one, so the union is widened by the
    // longest step a corner takes.
    const int steps = 256;
    Bounds3 out;
    Real pad = 0;
    Point3 prev[8];
    for (int s = 0; s <= steps; ++s) {
        Real t = start_time() + (end_time() - start_time()) * s / steps;
        Transform x = at(t);
        for (int c = 0; c < 8; ++c) {
            Point3 p = x(Point3(b[c & 1].x, b[(c >> 1) & 1].y, b[(c >> 2) & 1].z));
            out.extend(p);
            if (s > 0) pad = std::max(pad, distance(p, prev[c]));
            prev[c] = p;
        }
    }
    Vector3 d(pad, pad, pad);
    return {out.lo - d, out.hi + d};
}

}  // namespace snell
