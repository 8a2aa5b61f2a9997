#pragma once

#include "snell/accel/aggregate.h"

namespace snell {

// Uniform grid (slides 49-52): about lambda * N^(1/3) cells per axis, scaled to the box's
// shape; every primitive listed in each cell its bounds overlap; traversal by 3D-DDA
// (Amanatides and Woo 1987, "A fast voxel traversal algorithm for ray tracing") with
// mailboxing, stopping as soon as the nearest hit lies inside the current cell. Empty
// space is crossed a block of 4^3 cells at a time.
class Grid final : public Aggregate {
  public:
    explicit Grid(const std::vector<const Shape*>& shapes, double lambda = 4);
    bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const override;
    bool occluded(const Ray& ray, Real tmin, Real tmax) const override;
    size_t memory_bytes() const override;
    const int* resolution() const { return res_; }

  private:
    template <bool kAnyHit>
    bool traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const;
    int cell_of(Real x, int axis) const;

    std::vector<const Shape*> shapes_;
    std::vector<FlatPrim> prims_, unbounded_;
    Bounds3 bounds_;
    int res_[3] = {1, 1, 1};
    Vector3 cell_size_, inv_cell_size_;
    std::vector<uint32_t> cell_start_;  // cells + 1 offsets into cell_prims_
    std::vector<uint32_t> cell_prims_;
    // Blocks of kMacro^3 cells, and whether any of their cells lists a primitive: a ray
    // crosses an empty block in one step instead of cell by cell.
    static constexpr int kMacro = 4;
    int macro_res_[3] = {1, 1, 1};
    std::vector<uint8_t> macro_occupied_;
    uint64_t mailbox_owner_;
};

}  // namespace snell
