#pragma once

#include "snell/accel/aggregate.h"

namespace snell {

// Bounding volume hierarchy: binned surface-area-heuristic build (Wald 2007, "On fast
// construction of SAH-based bounding volume hierarchies"), subtrees built in parallel
// into a layout that does not depend on the thread count. Each 64-byte node holds the
// float boxes of its two children (rounded outward), so one cache line decides which
// children a ray enters; traversal visits the nearer child first and skips a child whose
// entry lies past the closest hit. Triangles are stored flat in leaf order.
class Bvh final : public Aggregate {
  public:
    explicit Bvh(const std::vector<const Shape*>& shapes);
    bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const override;
    bool occluded(const Ray& ray, Real tmin, Real tmax) const override;
    size_t memory_bytes() const override;
    size_t node_count() const { return nodes_.size(); }

    struct Child {
        uint32_t index;  // interior node, or first primitive of a leaf
        uint32_t count;  // primitives of a leaf; 0 for an interior node
    };
    struct alignas(64) Node {
        float lo[3][2], hi[3][2];  // [axis][child]
        Child child[2];
    };
    static_assert(sizeof(Node) == 64);

  private:
    template <bool kAnyHit>
    bool traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const;

    std::vector<const Shape*> shapes_;
    std::vector<FlatPrim> prims_, unbounded_;
    std::vector<Node> nodes_;
    Child root_{0, 0};
    Bounds3 root_bounds_;
};

}  // namespace snell
