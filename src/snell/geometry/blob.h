#pragma once

#include <vector>

#include "snell/accel/box_tree.h"
#include "snell/geometry/shape.h"

namespace snell {

// One metaball: field strength * (1 - r^2 / radius^2)^2 within `radius` of `center`, zero
// beyond (a negative strength subtracts).
struct BlobElement {
    Point3 center;
    Real radius = 1;
    Real strength = 1;
};

// Blob (metaballs): the surface where the summed field equals `threshold`, inside where
// it exceeds it. Along a ray each element's field is a quartic in t between the points
// where the ray enters and leaves its sphere, so the field is a piecewise quartic whose
// pieces are solved exactly by root isolation (math/polynomial.h): no step size, no thin
// feature missed. The elements a ray can meet come from a tree over their spheres' boxes,
// so thousands of elements stay fast. Normals are the field's gradient.
class Blob final : public TransformedShape {
  public:
    Blob(const Transform& world_from_object, std::vector<BlobElement> elements,
         Real threshold);
    const char* type_name() const override { return "blob"; }
    Bounds3 object_bounds() const override { return bounds_; }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return true; }
    void surface_points(const Ray& ray, std::vector<ShapeHit>* out) const override;
    // The summed field at an object-space point.
    Real field(const Point3& p) const;

  private:
    // Surface points with tmin < t < tmax (all of them, or the first when `first`).
    int roots(const Ray& world_ray, Real tmin, Real tmax, bool first,
              std::vector<Real>* out) const;

    std::vector<BlobElement> elements_;
    Real threshold_;
    Bounds3 bounds_;
    BoxTree tree_;
};

}  // namespace snell
