#pragma once

#include "snell/accel/aggregate.h"

namespace snell {

// Adaptive octree (slides 53-55): a cell holding more than `max_prims` primitives is
// split into 8 equal children, up to `max_depth`; empty cells are not split, nor a cell
// whose every primitive straddles every non-empty child (splitting would only copy the
// list). A triangle is listed in every leaf it overlaps (overlap.h; other primitives by
// their bounds), and mailboxing tests it once per ray. Children are visited front to back
// (Revelles et al. 2000), a cell entered past the closest hit is skipped, the walk stops
// at a hit before the current leaf's exit, and a leaf's candidates are tested four at a
// time (batch.h).
class Octree final : public Aggregate {
  public:
    explicit Octree(const std::vector<const Shape*>& shapes, int max_prims = 16,
                    int max_depth = 10);
    bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const override;
    bool occluded(const Ray& ray, Real tmin, Real tmax) const override;
    size_t memory_bytes() const override;

    struct Node {
        uint32_t first;  // interior: first of 8 consecutive children; leaf: first entry
        uint32_t count;  // leaf: number of primitives; interior: kInterior
    };
    static constexpr uint32_t kInterior = 0xFFFFFFFFu;

  private:
    template <bool kAnyHit>
    struct Walker;
    template <bool kAnyHit>
    bool traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const;
    void build(uint32_t node, const Bounds3& box, std::vector<uint32_t> prims,
               const HugeVector<Bounds3>& bounds, int depth, int max_prims,
               int max_depth);

    std::vector<const Shape*> shapes_;
    bool avx2_;  // a leaf's candidates tested four at a time in AVX2
    HugeVector<FlatPrim> prims_, unbounded_;
    Bounds3 root_box_;  // a cube
    std::vector<Node> nodes_;
    std::vector<Point3> mids_;  // centre of each interior node, by first child / 8
    std::vector<uint32_t> leaf_prims_;
    uint64_t mailbox_owner_;
};

}  // namespace snell
