#pragma once

#include "snell/geometry/shape.h"

namespace snell {

// Torus in the xz plane around the y axis: the points at distance `minor` from the circle
// of radius `major` (object space). The ray-torus quartic is solved on the part of the
// ray inside the bounding box, with the origin moved there first, by root isolation
// (math/polynomial.h): no holes at grazing angles or large distances.
// uv: u = azimuth / 2pi about +y, v = angle around the tube / 2pi, from the outer
// equator.
class Torus final : public TransformedShape {
  public:
    Torus(const Transform& world_from_object, Real major, Real minor)
        : TransformedShape(world_from_object), major_(major), minor_(minor) {
        init_extent();
    }
    const char* type_name() const override { return "torus"; }
    Bounds3 object_bounds() const override {
        Real r = major_ + minor_;
        return {{-r, -minor_, -r}, {r, minor_, r}};
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return true; }
    void surface_points(const Ray& ray, std::vector<ShapeHit>* out) const override;
    // Inside the solid torus (object space).
    bool inside(const Point3& p) const;

  private:
    // Roots of the quartic with tmin < t < tmax, ascending.
    int roots_on(const Ray& world_ray, Real tmin, Real tmax, Real* out) const;
    Real major_, minor_;
};

}  // namespace snell
