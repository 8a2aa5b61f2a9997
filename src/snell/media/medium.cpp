#include "snell/media/medium.h"

#include <cmath>

#include "snell/math/frame.h"

namespace snell {

namespace {
double hg(double cos, double g) {
    double d = 1 + g * g + 2 * g * cos;
    return (1 - g * g) / (4 * kPi * d * std::sqrt(std::max(d, 1e-300)));
}
}  // namespace

double HenyeyGreenstein::p(const Vector3& wo, const Vector3& wi) const {
    return hg(dot(wo, wi), g);
}

Vector3 HenyeyGreenstein::sample(const Vector3& wo, const Point2& u, double* pdf) const {
    // Inverting the cumulative distribution of cos = dot(wo, wi).
    double cos;
    if (std::abs(g) < 1e-3) {
        cos = 1 - 2 * u.x;
    } else {
        double s = (1 - g * g) / (1 + g - 2 * g * u.x);
        cos = -(1 + g * g - s * s) / (2 * g);
    }
    cos = std::clamp(cos, -1.0, 1.0);
    double sin = std::sqrt(std::max(0.0, 1 - cos * cos)), phi = 2 * kPi * u.y;
    Frame f = Frame::from_z(wo);
    Vector3 wi = f.from_local({sin * std::cos(phi), sin * std::sin(phi), cos});
    if (pdf) *pdf = hg(cos, g);
    return wi;
}

Medium::Medium(std::string name, const Color& sigma_a, const Color& sigma_s, double g,
               const Color& Le, std::shared_ptr<const DensityGrid> grid)
    : name_(std::move(name)),
      rgb_{sigma_a, sigma_s, sigma_a + sigma_s, Le},
      sigma_a_spectrum_(rgb_unbounded(sigma_a)),
      sigma_s_spectrum_(rgb_unbounded(sigma_s)),
      Le_spectrum_(rgb_unbounded(Le)),
      phase_{g},
      grid_(std::move(grid)) {
    if (grid_) rgb_.majorant = rgb_.sigma_t.max_component() * grid_->max_value;
}

MediumCoefficients Medium::coefficients(const SampledWavelengths* lambda) const {
    if (!lambda) return rgb_;
    MediumCoefficients c;
    const SampledWavelengths& l = *lambda;
    for (int i = 0; i < kSpectrumSamples; ++i) {
        c.sigma_a[i] = sigma_a_spectrum_(l[i]);
        c.sigma_s[i] = sigma_s_spectrum_(l[i]);
        c.Le[i] = Le_spectrum_(l[i]) * l.d65()[i];
    }
    c.sigma_t = c.sigma_a + c.sigma_s;
    if (grid_) c.majorant = c.sigma_t.max_component() * grid_->max_value;
    return c;
}

double DensityGrid::at(const Point3& p) const {
    double f[3];
    int i[3];
    const int n[3] = {nx, ny, nz};
    for (int a = 0; a < 3; ++a) {
        double ext = box.hi[a] - box.lo[a];
        double x = ext > 0 ? (p[a] - box.lo[a]) / ext * (n[a] - 1) : 0;
        if (!(x >= 0 && x <= n[a] - 1)) return 0;  // outside the box (or NaN)
        i[a] = std::min(static_cast<int>(x), std::max(0, n[a] - 2));
        f[a] = n[a] > 1 ? x - i[a] : 0;
    }
    auto v = [&](int x, int y, int z) {
        x = std::min(x, nx - 1), y = std::min(y, ny - 1), z = std::min(z, nz - 1);
        return double(values[(size_t(z) * ny + y) * nx + x]);
    };
    double c00 = v(i[0], i[1], i[2]) * (1 - f[0]) + v(i[0] + 1, i[1], i[2]) * f[0];
    double c10 =
        v(i[0], i[1] + 1, i[2]) * (1 - f[0]) + v(i[0] + 1, i[1] + 1, i[2]) * f[0];
    double c01 =
        v(i[0], i[1], i[2] + 1) * (1 - f[0]) + v(i[0] + 1, i[1], i[2] + 1) * f[0];
    double c11 =
        v(i[0], i[1] + 1, i[2] + 1) * (1 - f[0]) + v(i[0] + 1, i[1] + 1, i[2] + 1) * f[0];
    double c0 = c00 * (1 - f[1]) + c10 * f[1], c1 = c01 * (1 - f[1]) + c11 * f[1];
    return c0 * (1 - f[2]) + c1 * f[2];
}

bool Medium::grid_span(const Ray& ray, double tmax, double* t0, double* t1) const {
    double a = 0, b = tmax;
    for (int k = 0; k < 3; ++k) {
        double inv = 1 / ray.direction[k];
        double n = (grid_->box.lo[k] - ray.origin[k]) * inv,
               f = (grid_->box.hi[k] - ray.origin[k]) * inv;
        if (n > f) std::swap(n, f);
        if (n > a) a = n;  // NaN (a ray in a slab's plane) keeps the bound
        if (f < b) b = f;
    }
    *t0 = a;
    *t1 = b;
    return a < b;
}

Color Medium::transmittance(const MediumCoefficients& m, double d) {
    Color tr;
    for (int c = 0; c < 3; ++c)
        tr[c] =
            m.sigma_t[c] > 0 ? (std::isinf(d) ? 0.0 : std::exp(-m.sigma_t[c] * d)) : 1.0;
    return tr;
}

Color Medium::emission(const MediumCoefficients& m, double d) {
    Color e;
    if (m.Le.is_black()) return e;
    for (int c = 0; c < 3; ++c) {
        double st = m.sigma_t[c];
        if (st > 0)
            e[c] = m.sigma_a[c] * m.Le[c] *
                   (std::isinf(d) ? 1 / st : -std::expm1(-st * d) / st);
        else
            e[c] = 0;  // sigma_t = 0: no absorption, so no emission (and no 0 * inf)
    }
    return e;
}

Medium::Sample Medium::sample(const MediumCoefficients& m, double tmax, double u_channel,
                              double u_distance) {
    Sample s;
    if (m.sigma_s.is_black()) {
        // Absorption alone: nothing scatters, so the exact transmittance is the weight
        // (no distance to sample, no noise).
        s.t = tmax;
        s.weight = transmittance(m, tmax);
        return s;
    }
    int c = std::min(2, static_cast<int>(u_channel * 3));
    double st = m.sigma_t[c];
    double t = st > 0 ? -std::log1p(-u_distance) / st : kInfinity;
    if (t < tmax) {
        // Scattered at t: the density is the mean of sigma_t[k] exp(-sigma_t[k] t).
        Color tr = transmittance(m, t);
        double pdf = 0;
        for (int k = 0; k < 3; ++k) pdf += m.sigma_t[k] * tr[k];
        pdf /= 3;
        s.scattered = true;
        s.t = t;
        s.weight = pdf > 0 ? tr * m.sigma_s / pdf : Color(0);
        return s;
    }
    // Through to tmax: the probability is the mean of exp(-sigma_t[k] tmax).
    Color tr = transmittance(m, tmax);
    double p = (tr[0] + tr[1] + tr[2]) / 3;
    s.t = tmax;
    s.weight = p > 0 ? tr / p : Color(0);
    return s;
}

}  // namespace snell
