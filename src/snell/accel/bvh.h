#pragma once

#include "snell/accel/aggregate.h"
#include "snell/accel/batch.h"

namespace snell {

// Bounding volume hierarchy: binned surface-area-heuristic build (Wald 2007, "On fast
// construction of SAH-based bounding volume hierarchies"), subtrees built in parallel
// into a layout that does not depend on the thread count, then collapsed to an 8-wide
// tree (each node takes the largest-area grandchildren in place of its children). A
// 256-byte node holds the float boxes of its eight children (rounded outward), tested in
// double (four children per AVX2 instruction, two per SSE2 one); traversal visits the
// children nearest first and skips a child whose entry lies past the closest hit. Leaves
// are batches of four primitives (batch.h), met in traversal order in memory.
class Bvh final : public Aggregate {
  public:
    explicit Bvh(const std::vector<const Shape*>& shapes);
    bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const override;
    bool occluded(const Ray& ray, Real tmin, Real tmax) const override;
    size_t memory_bytes() const override;

    struct Child {
        uint32_t index;  // interior node; leaf: first primitive (binary tree) or batch
        uint32_t count;  // leaf: primitives (binary tree) or batches; interior: 0
    };
    struct alignas(64) Node {      // the binary tree of the build
        float lo[3][2], hi[3][2];  // [axis][child]
        Child child[2];
    };
    static_assert(sizeof(Node) == 64);
    static constexpr uint32_t kEmptySlot = 0xFFFFFFFFu;  // Child::count of an unused slot
    static constexpr int kWidth = 8;  // children per node of the traversed tree
    struct alignas(64) WideNode {
        float lo[3][kWidth], hi[3][kWidth];  // [axis][child]
        Child child[kWidth];
    };
    static_assert(sizeof(WideNode) == 32 * kWidth);

  private:
    template <bool kAnyHit, class Isa>
    bool traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const;
    template <bool kAnyHit>
    bool traverse_avx2(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const;
    bool avx2_ = false;  // whether the CPU runs the AVX2 traversal

    std::vector<const Shape*> shapes_;
    HugeVector<FlatPrim> unbounded_;
    struct LeafPrims {  // the build's primitives and the order its leaves list them in
        const HugeVector<FlatPrim>& prims;
        const HugeVector<uint32_t>& order;
    };
    uint32_t collapse(const HugeVector<Node>& bin, const Child& c,
                      const LeafPrims& leaf_prims);
    Child make_leaf(const Child& c, const LeafPrims& leaf_prims);
    HugeVector<Batch> batches_;  // leaf batches, in the order traversal meets them
    HugeVector<WideNode> nodes_;
    Child root_{0, 0};
    Bounds3 root_bounds_;
};

}  // namespace snell
