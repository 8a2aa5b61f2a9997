#pragma once

#include "snell/geometry/shape.h"

namespace snell {

// The part of a sphere that is kept (pbrt-v4's zmin, zmax, phimax about snell's y axis):
// the zone between two heights above the centre, and the azimuths from 0 to phi_max.
struct SphereCut {
    Real y_min = -kInfinity, y_max = kInfinity;  // clamped to [-radius, radius]
    Real phi_max = 2 * kPi;                      // radians, in (0, 2 pi]
};

// Sphere of `radius` about `center` (object space); with a transform, an exact ellipsoid.
// uv: u = azimuth / phi_max counter-clockwise about +y from +x, v = 0 at the lowest point
// kept and 1 at the highest (the poles for a whole sphere), linear in the polar angle.
// A cut sphere is an open surface, seen from both sides.
class Sphere final : public TransformedShape {
  public:
    Sphere(const Transform& world_from_object, const Point3& center, Real radius,
           const SphereCut& cut = {});
    const char* type_name() const override { return "sphere"; }
    Bounds3 object_bounds() const override {
        Vector3 r(radius_, radius_, radius_);
        Bounds3 b{center_ - r, center_ + r};
        b.lo.y = center_.y + y_min_, b.hi.y = center_.y + y_max_;
        return b;
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return !partial_; }
    std::optional<ShapeSample> sample_toward(uint32_t prim, const Point3& ref,
                                             Point2 u) const override;
    Real pdf_toward(uint32_t prim, const Point3& ref, const Vector3& wi,
                    const IsectPoint& on_shape) const override;

  protected:
    Real object_area() const override {
        return partial_ ? phi_max_ * radius_ * (y_max_ - y_min_)
                        : 4 * kPi * radius_ * radius_;
    }
    bool sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const override;

  private:
    void set_uv(const Vector3& dir, IsectPoint* isect) const;
    // Whether the object-space point p (on the sphere) lies in the part kept.
    bool kept(const Point3& p) const;
    Point3 center_;
    Real radius_;
    // The cut: heights above the centre, azimuth, the polar angles of the lowest and
    // highest heights; partial_ when anything is cut away.
    Real y_min_, y_max_, phi_max_, theta_low_, theta_high_;
    bool partial_;
    // Under a similarity map the sphere stays a sphere: its world centre and radius,
    // for sampling the cone it subtends (radius 0 when the map distorts it).
    Point3 world_center_;
    Real world_radius_ = 0;
};

}  // namespace snell
