// A small tree over boxes that lists every box a ray's line (or a part of it) crosses:
// what a CSG node needs of its children and a blob of its elements, where all the
// candidates matter, not only the nearest.
#pragma once

#include <cstdint>
#include <vector>

#include "snell/math/bounds.h"
#include "snell/math/ray.h"

namespace snell {

class BoxTree {
  public:
    BoxTree() = default;
    explicit BoxTree(std::vector<Bounds3> boxes);
    // Indices of the boxes the ray crosses for tmin <= t <= tmax, appended to *out.
    void query(const Ray& ray, Real tmin, Real tmax, std::vector<uint32_t>* out) const;
    size_t size() const { return boxes_.size(); }

  private:
    struct Node {
        Bounds3 box;
        uint32_t left = 0, right = 0;   // interior: children
        uint32_t first = 0, count = 0;  // leaf: a range of ids_
    };
    uint32_t build(std::vector<uint32_t>& ids, uint32_t begin, uint32_t end);

    std::vector<Bounds3> boxes_;
    std::vector<Node> nodes_;
    std::vector<uint32_t> ids_;
};

}  // namespace snell
