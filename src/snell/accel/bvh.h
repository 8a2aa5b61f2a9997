#pragma once

#include "snell/accel/aggregate.h"

namespace snell {

// Bounding volume hierarchy: binned surface-area-heuristic build (Wald 2007, "On fast
// construction of SAH-based bounding volume hierarchies"), subtrees built in parallel
// into a layout that does not depend on the thread count, then collapsed to a 4-wide tree
// (each node takes the largest-area grandchildren in place of its children). A 128-byte
// node holds the float boxes of its four children (rounded outward), tested in SSE2
// doubles; traversal visits the children nearest first and skips a child whose entry
// lies past the closest hit. Triangles are stored flat in leaf order.
class Bvh final : public Aggregate {
  public:
    explicit Bvh(const std::vector<const Shape*>& shapes);
    bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const override;
    bool occluded(const Ray& ray, Real tmin, Real tmax) const override;
    size_t memory_bytes() const override;

    struct Child {
        uint32_t index;  // interior node, or first primitive of a leaf
        uint32_t count;  // primitives of a leaf; 0 for an interior node
    };
    struct alignas(64) Node {      // the binary tree of the build
        float lo[3][2], hi[3][2];  // [axis][child]
        Child child[2];
    };
    static_assert(sizeof(Node) == 64);
    static constexpr uint32_t kEmptySlot = 0xFFFFFFFFu;  // Child::count of an unused slot
    struct alignas(64) Node4 {
        float lo[3][4], hi[3][4];  // [axis][child]
        Child child[4];
    };
    static_assert(sizeof(Node4) == 128);

  private:
    template <bool kAnyHit>
    bool traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const;

    std::vector<const Shape*> shapes_;
    std::vector<FlatPrim> prims_, unbounded_;
    uint32_t collapse(const std::vector<Node>& bin, const Child& c);
    std::vector<Node4> nodes_;
    Child root_{0, 0};
    Bounds3 root_bounds_;
};

}  // namespace snell
