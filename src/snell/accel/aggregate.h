// Accelerators: the chapter's findClosestIntersection (slide 33) over every primitive of
// the scene, and the any-hit query of shadow rays, behind one interface.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "snell/geometry/shape.h"

namespace snell {

// One primitive of one shape.
struct PrimRef {
    uint32_t shape;
    uint32_t prim;
};

class Aggregate {
  public:
    virtual ~Aggregate() = default;
    // Closest hit with tmin < t < tmax.
    virtual bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const = 0;
    // Whether any hit with tmin < t < tmax exists.
    virtual bool occluded(const Ray& ray, Real tmin, Real tmax) const = 0;
    // Bytes held by the structure (not counting the shapes themselves).
    virtual size_t memory_bytes() const = 0;
};

// Names accepted by make_aggregate.
std::span<const char* const> aggregate_names();
// Builds the named accelerator over every primitive of `shapes` (indexed by Shape::id);
// nullptr for an unknown name.
std::unique_ptr<Aggregate> make_aggregate(const std::string& name,
                                          const std::vector<const Shape*>& shapes);

// The primitive test every accelerator shares: skips the flat primitive a ray leaves
// (slide 42), then asks the shape.
inline bool test_primitive(const std::vector<const Shape*>& shapes, const PrimRef& ref,
                           const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) {
    if (ref.shape == ray.skip_shape) return false;
    const Shape* s = shapes[ref.shape];
    if (ref.shape == ray.origin_shape && ref.prim == ray.origin_prim && s->flat())
        return false;
    if (!s->intersect(ray, ref.prim, tmin, tmax, hit)) return false;
    hit->shape = ref.shape;
    hit->prim = ref.prim;
    return true;
}

// Splits the scene's primitives into bounded ones (for a spatial structure) and unbounded
// ones (infinite planes), which every query tests directly.
void collect_primitives(const std::vector<const Shape*>& shapes,
                        std::vector<PrimRef>* bounded, std::vector<Bounds3>* bounds,
                        std::vector<PrimRef>* unbounded);

}  // namespace snell
