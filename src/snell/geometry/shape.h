// The generic primitive interface (slide 32). A shape owns one or more primitives (a
// mesh owns one per triangle); accelerators work over (shape, primitive) pairs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "snell/geometry/interaction.h"
#include "snell/math/bounds.h"
#include "snell/math/ray.h"
#include "snell/math/transform.h"

namespace snell {

// Relative size of secondary-ray offsets: far above double rounding (1e-16), far below
// any feature a scene can show. Relative, so that a scene renders alike at any scale.
constexpr Real kOffsetScale = 1e-9;

class Shape {
  public:
    virtual ~Shape() = default;
    virtual const char* type_name() const = 0;
    // Number of primitives the accelerators see.
    virtual uint32_t primitive_count() const { return 1; }
    // World-space bounds of one primitive; infinite for unbounded shapes (planes).
    virtual Bounds3 bounds(uint32_t prim) const = 0;
    // The nearest hit of primitive `prim` with tmin < t < tmax; fills t, u, v only.
    virtual bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                           ShapeHit* hit) const = 0;
    // Fills the surface record of a hit this shape reported (point, normals, uv...).
    virtual void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const = 0;
    // A flat primitive can never be hit again by a ray leaving it (slide 42).
    virtual bool flat() const { return false; }
    // A closed solid (or a plane, bounding a half-space): it can be a CSG child.
    virtual bool closed() const { return false; }
    // Every point where the whole line o + t d meets this single-primitive shape, in
    // order (CSG needs them all). The default asks intersect() again past each point.
    virtual void surface_points(const Ray& ray, std::vector<ShapeHit>* out) const;
    // Number of triangles (for statistics).
    virtual uint64_t triangle_count() const { return 0; }
    // For a triangle primitive: its vertices, so accelerators can flatten it and test it
    // without a virtual call; false for every other primitive.
    virtual bool triangle(uint32_t /*prim*/, Point3* /*v*/) const { return false; }

    const Material* material = nullptr;
    uint32_t id = kNoShape;  // set by the scene: index in its shape table
    std::string name;
};

// Base of the analytic shapes: the ray goes into object space with the cached inverse
// (15.24), so a transformed shape stays exact (a scaled sphere is an exact ellipsoid).
class TransformedShape : public Shape {
  public:
    explicit TransformedShape(const Transform& world_from_object)
        : world_from_object_(world_from_object),
          object_from_world_(world_from_object.inverse()) {}
    Bounds3 bounds(uint32_t) const override {
        return world_from_object_(object_bounds());
    }
    virtual Bounds3 object_bounds() const = 0;

  protected:
    // Each concrete shape calls this at the end of its constructor: the size of its world
    // bounds, which scales secondary-ray offsets.
    void init_extent() { extent_ = length(bounds(0).diagonal()); }
    // Completes the record from object-space point and normal.
    void finish(const Ray& ray, const ShapeHit& hit, const Point3& p_obj,
                const Normal3& n_obj, IsectPoint* isect) const;
    Transform world_from_object_, object_from_world_;
    Real extent_ = 0;
};

// Roots of a t^2 + b t + c = 0, t0 <= t1, computed without cancellation.
bool solve_quadratic(Real a, Real b, Real c, Real* t0, Real* t1);

}  // namespace snell
