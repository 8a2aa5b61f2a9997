#pragma once

#include "snell/geometry/shape.h"

namespace snell {

// Disk of `radius` about the origin in the xz plane, normal +y (object space).
// uv: u = azimuth / 2pi, v = distance from the centre / radius.
class Disk final : public TransformedShape {
  public:
    Disk(const Transform& world_from_object, Real radius)
        : TransformedShape(world_from_object), radius_(radius) {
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
    Real object_area() const override { return kPi * radius_ * radius_; }
    bool sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const override;

  private:
    Real radius_;
};

}  // namespace snell
