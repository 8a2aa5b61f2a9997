// The Trowbridge-Reitz (GGX) microfacet distribution with anisotropic roughness
// (alpha_x, alpha_y), Smith's height-correlated masking-shadowing, and sampling of the
// visible normals (Heitz 2018, "Sampling the GGX distribution of visible normals"). All
// directions are in the shading frame, z the macro-normal.
#pragma once

#include <algorithm>
#include <cmath>

#include "snell/math/vector.h"
#include "snell/sampling/warp.h"

namespace snell {

inline Real cos2_theta(const Vector3& w) { return w.z * w.z; }
inline Real sin2_theta(const Vector3& w) { return std::max(Real(0), 1 - cos2_theta(w)); }
inline Real tan2_theta(const Vector3& w) { return sin2_theta(w) / cos2_theta(w); }
inline Real cos_phi(const Vector3& w) {
    Real s = std::sqrt(sin2_theta(w));
    return s == 0 ? 1 : std::clamp(w.x / s, Real(-1), Real(1));
}
inline Real sin_phi(const Vector3& w) {
    Real s = std::sqrt(sin2_theta(w));
    return s == 0 ? 0 : std::clamp(w.y / s, Real(-1), Real(1));
}
inline bool same_hemisphere(const Vector3& a, const Vector3& b) { return a.z * b.z > 0; }

//
// The same class holds Beckmann's distribution (Mitsuba's default for its rough BSDFs),
// with Smith's height-correlated term from its Lambda (the rational fit of Walter et
// al. 2007, as pbrt-v3 and Mitsuba compute it) and normals sampled from D(wm) cos(wm)
// exactly (Walter et al. 2007), not from the visible ones: pdf() is then that density,
// and every lobe that samples wm and asks pdf(w, wm) stays exact.
class TrowbridgeReitz {
  public:
    TrowbridgeReitz() = default;
    TrowbridgeReitz(Real ax, Real ay)
        : ax_(std::max(ax, Real(1e-4))), ay_(std::max(ay, Real(1e-4))) {
        smooth_ = std::max(ax, ay) < 1e-3;
    }
    static TrowbridgeReitz beckmann(Real ax, Real ay) {
        TrowbridgeReitz d(ax, ay);
        d.beckmann_ = true;
        return d;
    }
    bool is_beckmann() const { return beckmann_; }
    // Below this roughness a surface is treated as perfectly smooth (a delta lobe).
    bool effectively_smooth() const { return smooth_; }
    Real alpha_x() const { return ax_; }
    Real alpha_y() const { return ay_; }

    // Density of micro-normals wm (with respect to the macro-surface's projected area).
    Real D(const Vector3& wm) const {
        Real t2 = tan2_theta(wm);
        if (std::isinf(t2)) return 0;
        Real c4 = cos2_theta(wm) * cos2_theta(wm);
        if (c4 < 1e-16) return 0;
        Real e = t2 * (sqr(cos_phi(wm) / ax_) + sqr(sin_phi(wm) / ay_));
        if (beckmann_) return std::exp(-e) / (kPi * ax_ * ay_ * c4);
        return 1 / (kPi * ax_ * ay_ * c4 * sqr(1 + e));
    }
    Real lambda(const Vector3& w) const {
        Real t2 = tan2_theta(w);
        if (std::isinf(t2)) return 0;
        Real a2 = sqr(cos_phi(w) * ax_) + sqr(sin_phi(w) * ay_);
        if (beckmann_) {
            Real a = 1 / std::sqrt(a2 * t2);
            if (a >= 1.6) return 0;
            return (1 - 1.259 * a + 0.396 * a * a) / (3.535 * a + 2.181 * a * a);
        }
        return (std::sqrt(1 + a2 * t2) - 1) / 2;
    }
    Real G1(const Vector3& w) const { return 1 / (1 + lambda(w)); }
    Real G(const Vector3& wo, const Vector3& wi) const {
        return 1 / (1 + lambda(wo) + lambda(wi));
    }
    // Density of the normals visible from w: G1(w) max(0, w.wm) D(wm) / cos(theta_w).
    Real D(const Vector3& w, const Vector3& wm) const {
        return G1(w) / std::abs(w.z) * D(wm) * std::abs(dot(w, wm));
    }
    // The density of sample_wm's normals: the visible ones' (GGX), or D(wm) cos(wm)
    // (Beckmann, which does not depend on w).
    Real pdf(const Vector3& w, const Vector3& wm) const {
        return beckmann_ ? D(wm) * std::abs(wm.z) : D(w, wm);
    }

    // A visible normal for direction w (any hemisphere): Heitz 2018, with the spherical
    // cap sampling of Dupuy and Benyoub 2023 in the hemisphere-configuration space.
    Vector3 sample_wm(const Vector3& w, Point2 u) const {
        if (beckmann_) {
            // tan^2(theta) = -ln(1 - u) / (cos^2/ax^2 + sin^2/ay^2) at an azimuth drawn
            // from the anisotropic ellipse (Walter et al. 2007, eq. 28 and 29).
            Real phi = std::atan(ay_ / ax_ * std::tan(2 * kPi * u.y + kPi / 2));
            if (u.y > 0.5) phi += kPi;
            Real c = std::cos(phi), s = std::sin(phi);
            Real t2 = -std::log1p(-std::min(u.x, Real(1) - Real(1e-12))) /
                      (sqr(c / ax_) + sqr(s / ay_));
            Real cos_t = 1 / std::sqrt(1 + t2), sin_t = safe_sqrt(1 - cos_t * cos_t);
            return {sin_t * c, sin_t * s, cos_t};
        }
        Vector3 wh = normalize(Vector3(ax_ * w.x, ay_ * w.y, w.z));
        if (wh.z < 0) wh = -wh;
        // A point on the unit hemisphere's cap seen from wh.
        Real phi = 2 * kPi * u.x;
        Real z = (1 - u.y) * (1 + wh.z) - wh.z;
        Real s = safe_sqrt(1 - z * z);
        Vector3 c(s * std::cos(phi), s * std::sin(phi), z);
        Vector3 h = c + wh;  // the visible normal of the stretched (alpha = 1) surface
        return normalize(Vector3(ax_ * h.x, ay_ * h.y, std::max(Real(1e-6), h.z)));
    }

  private:
    Real ax_ = 1e-4, ay_ = 1e-4;
    bool smooth_ = true;
    bool beckmann_ = false;
};

}  // namespace snell
