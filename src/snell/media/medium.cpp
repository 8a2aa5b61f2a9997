#include "snell/media/medium.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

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
               const Color& Le, std::shared_ptr<const DensityGrid> grid,
               int majorant_cells)
    : name_(std::move(name)),
      rgb_{sigma_a, sigma_s, sigma_a + sigma_s, Le},
      sigma_a_spectrum_(rgb_unbounded(sigma_a)),
      sigma_s_spectrum_(rgb_unbounded(sigma_s)),
      Le_spectrum_(rgb_unbounded(Le)),
      phase_{g},
      grid_(std::move(grid)) {
    rgb_.sigma_t_max = rgb_.sigma_t.max_component();
    if (grid_) majorants_ = MajorantGrid::build(*grid_, majorant_cells);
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
    c.sigma_t_max = c.sigma_t.max_component();
    return c;
}

bool DensityGrid::coordinate(int a, double x, double* g) const {
    const int n = a == 0 ? nx : a == 1 ? ny : nz;
    const double ext = box.hi[a] - box.lo[a];
    double u = ext > 0 ? (x - box.lo[a]) / ext : 0.5;
    // Outside the box (or NaN); a point on a face, a rounding error from the world's
    // coordinates, is inside.
    if (!(u >= -1e-12 && u <= 1 + 1e-12)) return false;
    u = std::clamp(u, 0.0, 1.0);
    if (layout == Layout::kCorners)
        *g = u * (n - 1);
    else  // voxel centres at (i + 1/2) / n, the edge values held to the faces
        *g = std::clamp(u * n - 0.5, 0.0, double(n - 1));
    return true;
}

double DensityGrid::at(const Point3& p) const {
    double f[3];
    int i[3];
    const int n[3] = {nx, ny, nz};
    for (int a = 0; a < 3; ++a) {
        double x;
        if (!coordinate(a, p[a], &x)) return 0;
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

MajorantGrid MajorantGrid::build(const DensityGrid& g, int max_res) {
    MajorantGrid m;
    m.box = g.box;
    const int n[3] = {g.nx, g.ny, g.nz};
    const bool voxels = g.layout == DensityGrid::Layout::kVoxels;
    for (int a = 0; a < 3; ++a)
        m.res[a] = std::clamp(voxels ? n[a] : n[a] - 1, 1, max_res);
    m.bound.assign(size_t(m.res[0]) * m.res[1] * m.res[2], 0.0f);
    // Cell k of an axis spans [k, k + 1] / res of the box: in grid coordinates
    // [k (n-1), (k+1) (n-1)] / res for corners, [2kn - res, 2(k+1)n - res] / (2 res)
    // for voxels (clamped to the points). The points from the floor of one end to the
    // ceiling of the other weigh in there (exact, in integers).
    std::vector<int> lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a].resize(m.res[a]), hi[a].resize(m.res[a]);
        const int64_t r = m.res[a], c = n[a];
        for (int64_t k = 0; k < r; ++k) {
            int64_t l, h;
            if (voxels) {
                int64_t num0 = 2 * k * c - r, num1 = 2 * (k + 1) * c - r;
                l = num0 < 0 ? 0 : num0 / (2 * r);
                h = (num1 + 2 * r - 1) / (2 * r);
            } else {
                l = k * (c - 1) / r;
                h = ((k + 1) * (c - 1) + r - 1) / r;
            }
            lo[a][k] = static_cast<int>(l);
            hi[a][k] = static_cast<int>(std::min(c - 1, h));
        }
    }
    for (int z = 0; z < m.res[2]; ++z)
        for (int y = 0; y < m.res[1]; ++y)
            for (int x = 0; x < m.res[0]; ++x) {
                float b = 0;
                for (int k = lo[2][z]; k <= hi[2][z]; ++k)
                    for (int j = lo[1][y]; j <= hi[1][y]; ++j)
                        for (int i = lo[0][x]; i <= hi[0][x]; ++i)
                            b = std::max(b, g.values[(size_t(k) * g.ny + j) * g.nx + i]);
                m.bound[(size_t(z) * m.res[1] + y) * m.res[0] + x] = b;
            }
    return m;
}

MajorantSegments::MajorantSegments(const MajorantGrid& grid, const Ray& ray, double t0,
                                   double t1)
    : grid_(&grid), t_(t0), t1_(t1), done_(!(t0 < t1)) {
    for (int a = 0; a < 3; ++a) {
        const int res = grid.res[a];
        double ext = grid.box.hi[a] - grid.box.lo[a];
        // The ray in cell units along this axis: position at t0, cells per unit of t.
        double o = 0, d = 0;
        if (ext > 0) {
            o = (ray.origin[a] + ray.direction[a] * t0 - grid.box.lo[a]) / ext * res;
            d = ray.direction[a] / ext * res;
        }
        int cell = std::clamp(static_cast<int>(std::floor(o)), 0, res - 1);
        if (!(o == o)) cell = 0;  // NaN: stay in the first cell
        cell_[a] = cell;
        if (d > 0) {
            step_[a] = 1, stop_[a] = res;
            next_[a] = t0 + (cell + 1 - o) / d, delta_[a] = 1 / d;
        } else if (d < 0) {
            step_[a] = -1, stop_[a] = -1;
            next_[a] = t0 + (cell - o) / d, delta_[a] = -1 / d;
        } else {
            step_[a] = 0, stop_[a] = -2;
            next_[a] = kInfinity, delta_[a] = kInfinity;
        }
    }
}

bool MajorantSegments::next(double* ta, double* tb, double* bound) {
    if (done_) return false;
    int a = next_[0] < next_[1] ? (next_[0] < next_[2] ? 0 : 2)
                                : (next_[1] < next_[2] ? 1 : 2);
    *ta = t_;
    *bound = grid_->at(cell_[0], cell_[1], cell_[2]);
    // The span's end where it comes first, or where the ray steps out of the grid (the
    // same place but for rounding: the last cell reaches t1 exactly).
    if (!(next_[a] < t1_) || cell_[a] + step_[a] == stop_[a]) {
        *tb = t1_;
        done_ = true;
        return true;
    }
    *tb = t_ = next_[a];
    cell_[a] += step_[a];
    next_[a] += delta_[a];
    return true;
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
