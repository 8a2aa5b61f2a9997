#pragma once

#include "snell/geometry/shape.h"

namespace snell {

// Axis-aligned box [min, max] in object space; transformed, any parallelepiped.
// uv: on each face, the two other coordinates mapped to [0, 1].
class Box final : public TransformedShape {
  public:
    Box(const Transform& world_from_object, const Point3& lo, const Point3& hi)
        : TransformedShape(world_from_object), box_(lo, hi) {
        init_extent();
    }
    const char* type_name() const override { return "box"; }
    Bounds3 object_bounds() const override { return box_; }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return true; }

  protected:
    Real object_area() const override { return box_.surface_area(); }
    bool sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const override;

  private:
    Bounds3 box_;
};

}  // namespace snell
