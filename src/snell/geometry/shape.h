// The generic primitive interface (slide 32). A shape owns one or more primitives (a
// mesh owns one per triangle); accelerators work over (shape, primitive) pairs.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "snell/geometry/interaction.h"
#include "snell/math/bounds.h"
#include "snell/math/ray.h"
#include "snell/math/transform.h"

namespace snell {

// A point sampled on a surface: the record an emission texture reads (point, normals,
// uv, object-space point), and the density it was drawn with.
struct ShapeSample {
    IsectPoint isect;
    Real pdf = 0;
};

// Relative size of secondary-ray offsets: far above double rounding (1e-16), far below
// any feature a scene can show. Relative, so that a scene renders alike at any scale.
constexpr Real kOffsetScale = 1e-9;

// A surface that is not everywhere: a cut-out (pbrt-v4's shape alpha, glTF's
// alphaMode, Mitsuba's mask). A mesh asks it at each hit it finds, before the hit
// counts; a hit it cuts away lets the ray go on to what lies behind.
class SurfaceMask {
  public:
    virtual ~SurfaceMask() = default;
    // True where the surface is not there for this ray.
    virtual bool cut_away(const IsectPoint& isect, const Ray& ray) const = 0;
};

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
    // Levels of instances a hit through this shape records (0: a plain shape).
    virtual int instance_levels() const { return 0; }
    // Number of triangles (for statistics).
    virtual uint64_t triangle_count() const { return 0; }
    // For a triangle primitive: its vertices, so accelerators can flatten it and test it
    // without a virtual call; false for every other primitive.
    virtual bool triangle(uint32_t /*prim*/, Point3* /*v*/) const { return false; }

    // --- sampling points on the surface, so that any shape can be a light ---
    // Surface area of one primitive; 0 for a shape that cannot be sampled (it may still
    // emit: rays that hit it see its emission, but lights do not aim at it).
    virtual Real area(uint32_t /*prim*/) const { return 0; }
    // A point on the primitive; pdf with respect to area.
    virtual std::optional<ShapeSample> sample_area(uint32_t /*prim*/,
                                                   Point2 /*u*/) const {
        return std::nullopt;
    }
    // Density of sample_area at a point of the primitive.
    virtual Real pdf_area(uint32_t /*prim*/, const IsectPoint& /*on_shape*/) const {
        return 0;
    }
    // A point as seen from `ref`; pdf with respect to solid angle at ref. The default
    // converts an area sample (|cos| / d^2); spheres sample their cone of directions.
    virtual std::optional<ShapeSample> sample_toward(uint32_t prim, const Point3& ref,
                                                     Point2 u) const;
    // Density of sample_toward for the point `on_shape` seen from ref along wi.
    virtual Real pdf_toward(uint32_t prim, const Point3& ref, const Vector3& wi,
                            const IsectPoint& on_shape) const;

    const Material* material = nullptr;
    const Medium* interior = nullptr;  // the medium inside (a closed shape), or none
    uint32_t id = kNoShape;            // set by the scene: index in its shape table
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

    // Sampling through the transform: a shape that gives its object-space area and a
    // uniform object-space sampler can be sampled in world space; the density picks up
    // the area scaling of the map at the point (|det M| / |M^T n| for the unit world
    // normal n), so it stays exact under any affine transform.
    Real area(uint32_t prim) const override;
    std::optional<ShapeSample> sample_area(uint32_t prim, Point2 u) const override;
    Real pdf_area(uint32_t prim, const IsectPoint& on_shape) const override;

  protected:
    // Object-space surface area, 0 when the shape cannot be sampled.
    virtual Real object_area() const { return 0; }
    // A point uniform over the object-space surface: p, unit outward n, uv.
    virtual bool sample_object(Point2 /*u*/, Point3* /*p*/, Normal3* /*n*/,
                               Point2* /*uv*/) const {
        return false;
    }
    // The world/object area ratio at a point with unit world normal n.
    Real area_scale(const Normal3& n_world) const;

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
