#pragma once

#include "snell/geometry/shape.h"

namespace snell {

// Infinite plane through `point` with `normal` (object space; stored in world space,
// since affine maps take planes to planes). uv: coordinates in the plane's frame, u along
// +x and v along -z for a plane facing +y.
class Plane final : public Shape {
  public:
    Plane(const Transform& world_from_object, const Point3& point, const Normal3& normal);
    const char* type_name() const override { return "plane"; }
    Bounds3 bounds(uint32_t) const override;
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool flat() const override { return true; }
    bool closed() const override { return true; }  // the half-space behind the normal
    bool behind(const Point3& p) const { return dot(p - point_, normal_) < 0; }

  private:
    Transform object_from_world_;
    Point3 point_obj_, point_;
    Normal3 normal_obj_, normal_;
    Vector3 tu_, tv_;      // object-space tangents for uv
    Vector3 dpdu_, dpdv_;  // their world-space images
};

}  // namespace snell
