// Accelerators: the chapter's findClosestIntersection (slide 33) over every primitive of
// the scene, and the any-hit query of shadow rays, behind one interface.
#pragma once

#include <bit>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "snell/geometry/shape.h"
#include "snell/geometry/triangle.h"
#include "snell/util/huge_pages.h"

namespace snell {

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

// Whether a ray can be traced: a finite origin and a finite, non-zero direction. Each
// accelerator answers "no hit" for any other ray (one a NaN from a shader or an overflow
// made) before its walk, whose slab tests would otherwise see NaN bounds and never end.
inline bool traceable(const Ray& r) {
    // A sum is finite exactly when every term is (or it overflowed: then refused too).
    Real s = r.origin.x + r.origin.y + r.origin.z + r.direction.x + r.direction.y +
             r.direction.z;
    return s - s == 0 && (r.direction.x != 0 || r.direction.y != 0 || r.direction.z != 0);
}

// Names accepted by make_aggregate.
std::span<const char* const> aggregate_names();
// Builds the named accelerator over every primitive of `shapes` (indexed by Shape::id);
// nullptr for an unknown name.
std::unique_ptr<Aggregate> make_aggregate(const std::string& name,
                                          const std::vector<const Shape*>& shapes);

// One primitive as the accelerators store it: triangles flattened with their float
// vertices (tested inline, in double), anything else through its Shape. 48 bytes.
struct alignas(16) FlatPrim {
    float v0[3];
    uint32_t shape;
    float v1[3];
    uint32_t prim;
    float v2[3];
    uint32_t is_triangle;
};
static_assert(sizeof(FlatPrim) == 48);

// What an accelerator precomputes once per ray.
struct RayContext {
    const Ray& ray;
    TriangleRay tri;
    Vector3 inv_dir;
    int dir_is_neg[3];
    explicit RayContext(const Ray& r)
        : ray(r),
          tri(r),
          inv_dir(1 / r.direction.x, 1 / r.direction.y, 1 / r.direction.z) {
        for (int a = 0; a < 3; ++a) dir_is_neg[a] = inv_dir[a] < 0;
    }
};

// The scene's primitives, split into bounded ones (for a spatial structure) and unbounded
// ones (infinite planes) that every query tests directly.
struct PrimitiveSet {
    explicit PrimitiveSet(const std::vector<const Shape*>& shapes);
    std::vector<const Shape*> shapes;
    HugeVector<FlatPrim> bounded, unbounded;
    HugeVector<Bounds3> bounds;  // of `bounded`, same order
};

// The primitive test every accelerator shares: skips the shape a query excludes and the
// flat primitive a ray leaves (slide 42), then tests a triangle inline or asks the shape.
[[gnu::always_inline]] inline bool test_primitive(const std::vector<const Shape*>& shapes,
                                                  const FlatPrim& p, const RayContext& rc,
                                                  Real tmin, Real tmax, ShapeHit* hit) {
    const Ray& ray = rc.ray;
    if (p.shape == ray.skip_shape) return false;
    if (p.shape == ray.origin_shape && p.prim == ray.origin_prim &&
        (p.is_triangle || shapes[p.shape]->flat()))
        return false;
    if (p.is_triangle) {
        Real t, b1, b2;
        if (!intersect_triangle(rc.tri, Point3(p.v0[0], p.v0[1], p.v0[2]),
                                Point3(p.v1[0], p.v1[1], p.v1[2]),
                                Point3(p.v2[0], p.v2[1], p.v2[2]), tmin, tmax, &t, &b1,
                                &b2))
            return false;
        hit->t = t;
        hit->u = b1;
        hit->v = b2;
        hit->depth = 0;
    } else if (!shapes[p.shape]->intersect(ray, p.prim, tmin, tmax, hit)) {
        return false;
    }
    hit->shape = p.shape;
    hit->prim = p.prim;
    return true;
}

// Renumbers primitives in the order a structure's reference list first uses them, so that
// the primitives one cell or leaf tests lie together in memory (grids and octrees list a
// primitive by index in every cell it overlaps).
inline void reorder_by_first_use(std::vector<uint32_t>* refs,
                                 HugeVector<FlatPrim>* prims) {
    constexpr uint32_t kUnset = 0xFFFFFFFFu;
    std::vector<uint32_t> new_index(prims->size(), kUnset);
    HugeVector<FlatPrim> out;
    out.reserve(prims->size());
    for (uint32_t& r : *refs) {
        if (new_index[r] == kUnset) {
            new_index[r] = static_cast<uint32_t>(out.size());
            out.push_back((*prims)[r]);
        }
        r = new_index[r];
    }
    for (size_t i = 0; i < prims->size(); ++i)  // referenced by no cell: keep them anyway
        if (new_index[i] == kUnset) out.push_back((*prims)[i]);
    *prims = std::move(out);
}

// The next double above x (std::nextafter toward +inf, without the library call).
inline Real next_up(Real x) {
    if (!(x < kInfinity)) return x;
    if (x == 0) return std::numeric_limits<Real>::denorm_min();
    uint64_t b = std::bit_cast<uint64_t>(x);
    return std::bit_cast<Real>(x > 0 ? b + 1 : b - 1);
}

// Offers primitive p to a closest-hit search: keeps it if it is nearer than the best so
// far, or exactly as near with a smaller (shape, primitive) id, so that every accelerator
// resolves a tie (a ray through a shared edge) the same way, whatever its visiting order.
[[gnu::always_inline]] inline bool consider(const std::vector<const Shape*>& shapes,
                                            const FlatPrim& p, const RayContext& rc,
                                            Real tmin, Real* tmax, ShapeHit* best,
                                            bool found) {
    ShapeHit h;
    Real limit = found ? next_up(*tmax) : *tmax;
    if (!test_primitive(shapes, p, rc, tmin, limit, &h)) return false;
    if (found && h.t == *tmax &&
        (h.shape > best->shape || (h.shape == best->shape && h.prim > best->prim)))
        return false;
    *best = h;
    *tmax = h.t;
    return true;
}

// Tests a list of primitives: the closest hit (narrowing *tmax), or any hit. `found`
// says whether *hit already holds a hit.
template <bool kAnyHit>
inline bool test_primitives(const std::vector<const Shape*>& shapes,
                            const FlatPrim* prims, size_t n, const RayContext& rc,
                            Real tmin, Real* tmax, ShapeHit* hit, bool found = false) {
    for (size_t i = 0; i < n; ++i) {
        if (kAnyHit) {
            ShapeHit h;
            if (test_primitive(shapes, prims[i], rc, tmin, *tmax, &h)) return true;
        } else if (consider(shapes, prims[i], rc, tmin, tmax, hit, found)) {
            found = true;
        }
    }
    return found;
}

}  // namespace snell
