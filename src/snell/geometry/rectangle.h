#pragma once

#include "snell/geometry/shape.h"

namespace snell {

// The parallelogram corner + s u + t v, (s, t) in [0,1]^2, with normal u x v (world
// space, after the object's transform). uv = (s, t). The surface of area lights.
class Rectangle final : public Shape {
  public:
    Rectangle(const Transform& world_from_object, const Point3& corner, const Vector3& u,
              const Vector3& v);
    const char* type_name() const override { return "rectangle"; }
    Bounds3 bounds(uint32_t) const override;
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool flat() const override { return true; }
    Real area(uint32_t) const override { return area_; }
    std::optional<ShapeSample> sample_area(uint32_t prim, Point2 u) const override;
    Real pdf_area(uint32_t, const IsectPoint&) const override { return 1 / area_; }
    const Point3& corner() const { return corner_; }
    const Vector3& u() const { return u_; }
    const Vector3& v() const { return v_; }

  private:
    void fill_at(Real s, Real t, IsectPoint* isect) const;
    Transform object_from_world_;
    Point3 corner_;
    Vector3 u_, v_;
    Normal3 n_;
    Vector3 du_, dv_;  // dual basis: s = (p - corner) . du_, t = (p - corner) . dv_
    Real area_, extent_;
};

}  // namespace snell
