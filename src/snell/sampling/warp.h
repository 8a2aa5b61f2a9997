// Warps from uniform samples in [0,1)^n to the distributions light transport draws from,
// each with its density, and tabulated distributions (piecewise-constant in 1D and 2D)
// for environment maps, filters and light selection. Densities are with respect to
// solid angle for directions and to area for points.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "snell/math/vector.h"

namespace snell {

constexpr Real kInvPi = 1 / kPi;
constexpr Real kInv2Pi = 1 / (2 * kPi);
constexpr Real kInv4Pi = 1 / (4 * kPi);
// The largest double below 1: what a sample in [0, 1) may be at most.
constexpr Real kOneMinusEpsilon = 0x1.fffffffffffffp-1;

inline Real safe_sqrt(Real x) { return std::sqrt(std::max(Real(0), x)); }
inline Real sqr(Real x) { return x * x; }

// Shirley and Chiu's concentric map of the square onto the unit disk.
Point2 sample_disk_concentric(Point2 u);
// Cosine-weighted hemisphere about +z: pdf = cos(theta) / pi.
Vector3 sample_cosine_hemisphere(Point2 u);
inline Real cosine_hemisphere_pdf(Real cos_theta) { return cos_theta * kInvPi; }
Vector3 sample_uniform_sphere(Point2 u);

// Clarberg's (2008) octahedral equal-area map between the unit square and the unit
// sphere, as pbrt-v4 stores environment images: the square's centre is +z, its corners
// -z, its inner diamond the upper hemisphere. Every texel covers the same solid angle,
// 4 pi / (width * height). The two are inverses of each other.
Vector3 equal_area_square_to_sphere(Point2 p);
Point2 equal_area_sphere_to_square(const Vector3& d);
Vector3 sample_uniform_hemisphere(Point2 u);
// Uniform over the cone of directions about +z within acos(cos_max): pdf = 1 / (2 pi (1 -
// cos_max)).
Vector3 sample_uniform_cone(Point2 u, Real cos_max);
inline Real uniform_cone_pdf(Real cos_max) { return 1 / (2 * kPi * (1 - cos_max)); }
// Barycentrics (b0, b1, b2) uniform over a triangle (Heitz 2019's low-distortion map).
void sample_uniform_triangle(Point2 u, Real b[3]);
// Veach's power heuristic with exponent 2, for nf and ng samples.
inline Real power_heuristic(Real nf, Real f_pdf, Real ng, Real g_pdf) {
    Real f = nf * f_pdf, g = ng * g_pdf;
    if (std::isinf(f * f)) return 1;
    if (f == 0 && g == 0) return 0;
    return f * f / (f * f + g * g);
}
// A tent of radius r about 0, as a density on [-r, r].
Real sample_tent(Real u, Real r);

// A piecewise-constant density over [min, max] with one bin per function value; the
// function's absolute values are the weights (negative lobes of filters are sampled by
// their magnitude).
class Distribution1D {
  public:
    Distribution1D() = default;
    Distribution1D(std::span<const Real> f, Real min = 0, Real max = 1);
    size_t size() const { return func_.size(); }
    Real integral() const { return integral_; }
    // A point x in [min, max) with density pdf; *bin the bin it fell in.
    Real sample(Real u, Real* pdf = nullptr, size_t* bin = nullptr) const;
    // One of the bins, chosen with probability proportional to its weight.
    size_t sample_discrete(Real u, Real* pmf = nullptr, Real* u_remapped = nullptr) const;
    Real pdf(Real x) const;  // density at x
    Real pmf(size_t bin) const {
        return integral_ > 0 ? func_[bin] * (max_ - min_) / (integral_ * size())
                             : 1.0 / size();
    }

  private:
    std::vector<Real> func_, cdf_;
    Real min_ = 0, max_ = 1, integral_ = 0;
};

// A piecewise-constant density over [0,1]^2 from an nu x nv table (row-major, v rows),
// sampled as the marginal over v then the conditional over u.
class Distribution2D {
  public:
    Distribution2D() = default;
    Distribution2D(std::span<const Real> f, int nu, int nv);
    Point2 sample(Point2 u, Real* pdf) const;
    Real pdf(Point2 p) const;
    Real integral() const { return marginal_.integral(); }

  private:
    std::vector<Distribution1D> conditional_;
    Distribution1D marginal_;
};

}  // namespace snell
