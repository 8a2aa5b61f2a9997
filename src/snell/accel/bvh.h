#pragma once

#include "snell/accel/aggregate.h"

namespace snell {

// Bounding volume hierarchy: binned surface-area-heuristic build (Wald 2007, "On fast
// construction of SAH-based bounding volume hierarchies"), nodes flattened depth first
// (the first child follows its parent), traversal nearer child first, skipping a child
// whose entry lies past the closest hit so far.
class Bvh final : public Aggregate {
  public:
    explicit Bvh(const std::vector<const Shape*>& shapes);
    bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const override;
    bool occluded(const Ray& ray, Real tmin, Real tmax) const override;
    size_t memory_bytes() const override;
    size_t node_count() const { return nodes_.size(); }

    struct alignas(64) Node {
        Bounds3 bounds;
        uint32_t offset;  // leaf: first primitive; interior: index of the second child
        uint16_t count;   // primitives in a leaf, 0 for an interior node
        uint16_t axis;    // split axis of an interior node
    };

  private:
    template <bool kAnyHit>
    bool traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const;
    uint32_t build(std::vector<Bounds3>& bounds, std::vector<Point3>& centroids,
                   uint32_t begin, uint32_t end, int depth);

    std::vector<const Shape*> shapes_;
    std::vector<PrimRef> refs_, unbounded_;
    std::vector<Node> nodes_;
};

}  // namespace snell
