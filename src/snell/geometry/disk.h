#pragma once

#include <algorithm>

#include "snell/geometry/shape.h"

namespace snell {

// Disk of `radius` about the origin in the xz plane, normal +y (object space); with an
// inner radius an annulus, and with phi_max < 2 pi a sector (pbrt-v4's innerradius,
// phimax). uv: u = azimuth / phi_max, v = distance from the centre / radius; or with
// pbrt_v, pbrt-v4's v = (radius - distance) / (radius - inner radius), 0 at the rim.
class Disk final : public TransformedShape {
  public:
    Disk(const Transform& world_from_object, Real radius, Real inner_radius = 0,
         Real phi_max = 2 * kPi, bool pbrt_v = false)
        : TransformedShape(world_from_object),
          radius_(radius),
          inner_(std::clamp(inner_radius, Real(0), radius)),
          phi_max_(std::clamp(phi_max, Real(0), 2 * kPi)),
          partial_(inner_ > 0 || phi_max_ < 2 * kPi),
          pbrt_v_(pbrt_v) {
        init_extent();
    }
    const char* type_name() const override { return "disk"; }
    Bounds3 object_bounds() const override {
        return {{-radius_, 0, -radius_}, {radius_, 0, radius_}};
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool flat() const override { return true; }

  protected:
    Real object_area() const override {
        return partial_ ? phi_max_ / 2 * (radius_ * radius_ - inner_ * inner_)
                        : kPi * radius_ * radius_;
    }
    bool sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const override;

  private:
    // v at distance rho from the centre, and dv/drho's inverse (drho/dv).
    Real v_of(Real rho) const {
        return pbrt_v_ ? (radius_ - rho) / (radius_ - inner_) : rho / radius_;
    }
    Real rho_per_v() const { return pbrt_v_ ? -(radius_ - inner_) : radius_; }
    Real radius_, inner_, phi_max_;
    bool partial_, pbrt_v_;
};

}  // namespace snell
