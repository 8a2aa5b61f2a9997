#pragma once

#include "snell/accel/aggregate.h"

namespace snell {

// Uniform grid (slides 49-52): lambda * N^(1/3) cells per axis, scaled to the box's
// shape; every primitive listed in each cell it overlaps (triangles by the exact
// triangle-box test, see overlap.h); traversal by 3D-DDA (Amanatides and Woo 1987, "A
// fast voxel traversal algorithm for ray tracing") with mailboxing, stopping as soon as
// the nearest hit lies inside the current cell. Empty space is skipped by blocks of 4^3
// cells that know their distance to the nearest occupied block, so a ray crosses a whole
// empty cube of blocks in one step. lambda = 2.3 (about 12 cells per primitive) measured
// fastest on the Stanford dragon among 1.3 to 2.9 (docs/performance.md).
class Grid final : public Aggregate {
  public:
    explicit Grid(const std::vector<const Shape*>& shapes, double lambda = 2.3);
    bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const override;
    bool occluded(const Ray& ray, Real tmin, Real tmax) const override;
    size_t memory_bytes() const override;
    const int* resolution() const { return res_; }

  private:
    template <bool kAnyHit, class Isa>
    bool traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const;
    template <bool kAnyHit>
    bool traverse_avx2(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const;
    int cell_of(Real x, int axis) const;

    std::vector<const Shape*> shapes_;
    bool avx2_;  // candidates of a cell tested four at a time in AVX2
    HugeVector<FlatPrim> prims_, unbounded_;
    Bounds3 bounds_;
    int res_[3] = {1, 1, 1};
    Vector3 cell_size_, inv_cell_size_;
    std::vector<uint32_t> cell_start_;  // cells + 1 offsets into cell_prims_
    std::vector<uint32_t> cell_prims_;
    // Blocks of kMacro^3 cells, each with its Chebyshev distance (in blocks, at most
    // kFarBlock) to the nearest block whose cells list a primitive, 0 for such a block: a
    // ray crosses the empty cube around an empty block in one step.
    static constexpr int kMacro = 4;
    static constexpr uint8_t kFarBlock = 255;
    int macro_res_[3] = {1, 1, 1};
    std::vector<uint8_t> macro_dist_;
    uint64_t mailbox_owner_;
};

}  // namespace snell
