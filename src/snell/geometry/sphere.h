#pragma once

#include "snell/geometry/shape.h"

namespace snell {

// Sphere of `radius` about `center` (object space); with a transform, an exact ellipsoid.
// uv: u = azimuth / 2pi counter-clockwise about +y from +x, v = 1 at the top pole.
class Sphere final : public TransformedShape {
  public:
    Sphere(const Transform& world_from_object, const Point3& center, Real radius);
    const char* type_name() const override { return "sphere"; }
    Bounds3 object_bounds() const override {
        Vector3 r(radius_, radius_, radius_);
        return {center_ - r, center_ + r};
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return true; }
    std::optional<ShapeSample> sample_toward(uint32_t prim, const Point3& ref,
                                             Point2 u) const override;
    Real pdf_toward(uint32_t prim, const Point3& ref, const Vector3& wi,
                    const IsectPoint& on_shape) const override;

  protected:
    Real object_area() const override { return 4 * kPi * radius_ * radius_; }
    bool sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const override;

  private:
    void set_uv(const Vector3& dir, IsectPoint* isect) const;
    Point3 center_;
    Real radius_;
    // Under a similarity map the sphere stays a sphere: its world centre and radius,
    // for sampling the cone it subtends (radius 0 when the map distorts it).
    Point3 world_center_;
    Real world_radius_ = 0;
};

}  // namespace snell
