#pragma once

#include <algorithm>

#include "snell/geometry/shape.h"

namespace snell {

// Cylinder of `radius` about the y axis from y = 0 to y = height, optionally capped
// (then a closed solid), and with phi_max < 2 pi only the azimuths from 0 to phi_max
// (pbrt-v4's phimax; the caps are then sectors, and the solid is open).
// uv on the side: u = azimuth / phi_max, v = y / height; on a cap v = distance / radius.
class Cylinder final : public TransformedShape {
  public:
    Cylinder(const Transform& world_from_object, Real radius, Real height, bool capped,
             Real phi_max = 2 * kPi)
        : TransformedShape(world_from_object),
          radius_(radius),
          height_(height),
          phi_max_(std::clamp(phi_max, Real(0), 2 * kPi)),
          capped_(capped) {
        init_extent();
    }
    const char* type_name() const override { return "cylinder"; }
    Bounds3 object_bounds() const override {
        return {{-radius_, 0, -radius_}, {radius_, height_, radius_}};
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return capped_ && phi_max_ >= 2 * kPi; }

  protected:
    Real object_area() const override;
    bool sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const override;

  private:
    Real radius_, height_, phi_max_;
    bool capped_;
};

// Cone with its base of `radius` at y = 0 and its apex at y = height, optionally capped.
class Cone final : public TransformedShape {
  public:
    Cone(const Transform& world_from_object, Real radius, Real height, bool capped)
        : TransformedShape(world_from_object),
          radius_(radius),
          height_(height),
          capped_(capped) {
        init_extent();
    }
    const char* type_name() const override { return "cone"; }
    Bounds3 object_bounds() const override {
        return {{-radius_, 0, -radius_}, {radius_, height_, radius_}};
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return capped_; }

  private:
    Real radius_, height_;
    bool capped_;
};

}  // namespace snell
