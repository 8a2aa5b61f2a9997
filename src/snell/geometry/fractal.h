// Fractals by distance-estimated ray marching (Hart, Sandin and Kauffman 1989, "Ray
// tracing deterministic 3-D fractals"): quaternion Julia sets and the Mandelbulb. A
// distance estimate d(p) is a lower bound on the distance to the set, so the ray can
// advance by d safely; it stops once d falls below `accuracy` times the set's size (the
// clear accuracy parameter: the hit lies within that distance of the true surface).
// Normals are the gradient of the estimate, by central differences. The inside (the orbit
// never escapes) is a closed solid, so fractals are CSG children too: crossings out of
// the set are found by stepping through it with the escape test and bisecting.
#pragma once

#include "snell/geometry/shape.h"

namespace snell {

class DistanceEstimated : public TransformedShape {
  public:
    DistanceEstimated(const Transform& world_from_object, Real bound_radius,
                      int iterations, Real accuracy);
    Bounds3 object_bounds() const override {
        Vector3 r(bound_radius_, bound_radius_, bound_radius_);
        return {Point3(-r.x, -r.y, -r.z), Point3(r.x, r.y, r.z)};
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return true; }
    void surface_points(const Ray& ray, std::vector<ShapeHit>* out) const override;

    // A lower bound on the distance from p (object space) to the set; <= 0 inside.
    virtual Real distance(const Point3& p) const = 0;
    // Whether p's orbit stays bounded for every iteration.
    virtual bool inside(const Point3& p) const = 0;

  protected:
    Real bound_radius_;
    int iterations_;
    Real epsilon_;  // accuracy * bound radius

  private:
    // The part of the (object-space) line inside the bounding sphere.
    bool bounding_interval(const Ray& r, Real* t0, Real* t1) const;
    enum class March { kMiss, kSurface, kInside };
    // Marches from t0 (object-space ray) to the first surface point before t1; or finds
    // the ray inside the set at t0 or within the tolerance's skin after it.
    March march(const Ray& r, Real t0, Real t1, Real* t) const;
    // From a point inside the set at t, the t where the ray leaves it (t1 if it does not
    // before t1).
    Real walk_out(const Ray& r, Real t, Real t1) const;
};

// Quaternion Julia set: z <- z^2 + c, with the 3D slice (x, y, z, slice) of 4D space.
class JuliaSet final : public DistanceEstimated {
  public:
    JuliaSet(const Transform& world_from_object, const Real c[4], int iterations,
             Real slice, Real accuracy);
    const char* type_name() const override { return "julia"; }
    Real distance(const Point3& p) const override;
    bool inside(const Point3& p) const override;

  private:
    bool orbit(const Point3& p, Real* r, Real* dr) const;
    Real c_[4], slice_;
};

// The Mandelbulb: z <- z^power + p in spherical coordinates (White and Nylander 2009).
class Mandelbulb final : public DistanceEstimated {
  public:
    Mandelbulb(const Transform& world_from_object, Real power, int iterations,
               Real accuracy);
    const char* type_name() const override { return "mandelbulb"; }
    Real distance(const Point3& p) const override;
    bool inside(const Point3& p) const override;

  private:
    bool orbit(const Point3& p, Real* r, Real* dr) const;
    Real power_;
};

}  // namespace snell
