#pragma once

#include "snell/geometry/shape.h"

namespace snell {

// Sphere of `radius` about `center` (object space); with a transform, an exact ellipsoid.
// uv: u = azimuth / 2pi counter-clockwise about +y from +x, v = 1 at the top pole.
class Sphere final : public TransformedShape {
  public:
    Sphere(const Transform& world_from_object, const Point3& center, Real radius)
        : TransformedShape(world_from_object), center_(center), radius_(radius) {
        init_extent();
    }
    const char* type_name() const override { return "sphere"; }
    Bounds3 object_bounds() const override {
        Vector3 r(radius_, radius_, radius_);
        return {center_ - r, center_ + r};
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return true; }

  private:
    Point3 center_;
    Real radius_;
};

}  // namespace snell
