#include "snell/sampling/warp.h"

#include <algorithm>

namespace snell {

Point2 sample_disk_concentric(Point2 u) {
    Real ox = 2 * u.x - 1, oy = 2 * u.y - 1;
    if (ox == 0 && oy == 0) return {0, 0};
    Real r, theta;
    if (std::abs(ox) > std::abs(oy)) {
        r = ox;
        theta = kPi / 4 * (oy / ox);
    } else {
        r = oy;
        theta = kPi / 2 - kPi / 4 * (ox / oy);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

Vector3 sample_cosine_hemisphere(Point2 u) {
    Point2 d = sample_disk_concentric(u);
    Real z = safe_sqrt(1 - d.x * d.x - d.y * d.y);
    return {d.x, d.y, z};
}

Vector3 equal_area_square_to_sphere(Point2 p) {
    // Fold the square onto the octahedron |x| + |y| + |z| = 1: in the quadrant of
    // (u, v), r is the distance from the pole, phi the angle within the quadrant.
    double u = 2 * p.x - 1, v = 2 * p.y - 1;
    double au = std::abs(u), av = std::abs(v);
    double signed_distance = 1 - (au + av);
    double r = 1 - std::abs(signed_distance);
    double phi = (r == 0 ? 1 : (av - au) / r + 1) * kPi / 4;
    double z = std::copysign(1 - r * r, signed_distance);
    double s = r * std::sqrt(std::max(0.0, 2 - r * r));
    return {std::copysign(std::cos(phi), u) * s, std::copysign(std::sin(phi), v) * s, z};
}

Point2 equal_area_sphere_to_square(const Vector3& d) {
    double x = std::abs(d.x), y = std::abs(d.y), z = std::abs(d.z);
    double r = std::sqrt(std::max(0.0, 1 - z));
    double a = std::max(x, y), b = std::min(x, y);
    double phi = (a == 0 ? 0 : std::atan(b / a)) * 2 / kPi;
    if (x < y) phi = 1 - phi;
    double v = phi * r, u = r - v;
    if (d.z < 0) {
        std::swap(u, v);
        u = 1 - u;
        v = 1 - v;
    }
    u = std::copysign(u, d.x);
    v = std::copysign(v, d.y);
    return {(u + 1) / 2, (v + 1) / 2};
}

Vector3 sample_uniform_sphere(Point2 u) {
    Real z = 1 - 2 * u.x;
    Real r = safe_sqrt(1 - z * z), phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Vector3 sample_uniform_hemisphere(Point2 u) {
    Real z = u.x;
    Real r = safe_sqrt(1 - z * z), phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Vector3 sample_uniform_cone(Point2 u, Real cos_max) {
    Real cos_t = (1 - u.x) + u.x * cos_max;
    Real sin_t = safe_sqrt(1 - cos_t * cos_t), phi = 2 * kPi * u.y;
    return {std::cos(phi) * sin_t, std::sin(phi) * sin_t, cos_t};
}

void sample_uniform_triangle(Point2 u, Real b[3]) {
    Real b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2;
        b0 = u.x - b1;
    }
    b[0] = b0;
    b[1] = b1;
    b[2] = 1 - b0 - b1;
}

Real sample_tent(Real u, Real r) {
    // Inverse CDF of each half: the density on [-r, 0] rises linearly to 1 / r.
    if (u < 0.5) return -r + r * std::sqrt(2 * u);
    return r - r * std::sqrt(2 - 2 * u);
}

Distribution1D::Distribution1D(std::span<const Real> f, Real min, Real max)
    : func_(f.begin(), f.end()), cdf_(f.size() + 1), min_(min), max_(max) {
    for (Real& v : func_) v = std::abs(v);
    size_t n = func_.size();
    cdf_[0] = 0;
    for (size_t i = 1; i <= n; ++i)
        cdf_[i] = cdf_[i - 1] + func_[i - 1] * (max - min) / n;
    integral_ = cdf_[n];
    if (integral_ == 0) {
        for (size_t i = 1; i <= n; ++i) cdf_[i] = Real(i) / n;
    } else {
        for (size_t i = 1; i <= n; ++i) cdf_[i] /= integral_;
    }
    cdf_[n] = 1;
}

size_t Distribution1D::sample_discrete(Real u, Real* pmf, Real* u_remapped) const {
    // The last bin whose cdf is <= u; bins of zero weight are never chosen.
    size_t n = func_.size();
    size_t i = std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin();
    i = std::clamp<size_t>(i == 0 ? 0 : i - 1, 0, n - 1);
    while (i + 1 < n && cdf_[i + 1] == cdf_[i]) ++i;
    if (pmf) *pmf = this->pmf(i);
    if (u_remapped) {
        Real w = cdf_[i + 1] - cdf_[i];
        *u_remapped = w > 0 ? std::min((u - cdf_[i]) / w, kOneMinusEpsilon) : 0;
    }
    return i;
}

Real Distribution1D::sample(Real u, Real* pdf, size_t* bin) const {
    Real du;
    size_t i = sample_discrete(u, nullptr, &du);
    if (bin) *bin = i;
    if (pdf) *pdf = integral_ > 0 ? func_[i] / integral_ : 1 / (max_ - min_);
    Real x = min_ + (max_ - min_) * (i + du) / func_.size();
    return std::min(x, std::nextafter(max_, min_));
}

Real Distribution1D::pdf(Real x) const {
    size_t n = func_.size();
    Real t = (x - min_) / (max_ - min_);
    if (!(t >= 0 && t <= 1)) return 0;
    size_t i = std::min(static_cast<size_t>(t * n), n - 1);
    return integral_ > 0 ? func_[i] / integral_ : 1 / (max_ - min_);
}

Distribution2D::Distribution2D(std::span<const Real> f, int nu, int nv) {
    std::vector<Real> marg(nv);
    conditional_.reserve(nv);
    for (int v = 0; v < nv; ++v) {
        conditional_.emplace_back(f.subspan(size_t(v) * nu, nu));
        marg[v] = conditional_.back().integral();
    }
    marginal_ = Distribution1D(marg);
}

Point2 Distribution2D::sample(Point2 u, Real* pdf) const {
    Real pv, pu;
    size_t row;
    Real y = marginal_.sample(u.y, &pv, &row);
    Real x = conditional_[row].sample(u.x, &pu);
    *pdf = pu * pv;
    return {x, y};
}

Real Distribution2D::pdf(Point2 p) const {
    size_t nv = conditional_.size();
    size_t row = std::min(static_cast<size_t>(std::clamp(p.y, 0.0, 1.0) * nv), nv - 1);
    return marginal_.pdf(p.y) * conditional_[row].pdf(p.x);
}

}  // namespace snell
