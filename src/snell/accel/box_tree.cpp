#include "snell/accel/box_tree.h"

#include <algorithm>
#include <numeric>

namespace snell {

BoxTree::BoxTree(std::vector<Bounds3> boxes) : boxes_(std::move(boxes)) {
    if (boxes_.empty()) return;
    std::vector<uint32_t> ids(boxes_.size());
    std::iota(ids.begin(), ids.end(), 0u);
    build(ids, 0, static_cast<uint32_t>(ids.size()));
}

// Median splits on the widest axis of the centres: depth log2(n / 4).
uint32_t BoxTree::build(std::vector<uint32_t>& ids, uint32_t begin, uint32_t end) {
    uint32_t index = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back({});
    Bounds3 box, centres;
    for (uint32_t i = begin; i < end; ++i) {
        box.extend(boxes_[ids[i]]);
        centres.extend(boxes_[ids[i]].centroid());
    }
    nodes_[index].box = box;
    if (end - begin <= 4) {
        nodes_[index].first = static_cast<uint32_t>(ids_.size());
        nodes_[index].count = end - begin;
        ids_.insert(ids_.end(), ids.begin() + begin, ids.begin() + end);
        return index;
    }
    int axis = centres.max_extent();
    uint32_t mid = (begin + end) / 2;
    std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end,
                     [&](uint32_t a, uint32_t b) {
                         return boxes_[a].centroid()[axis] < boxes_[b].centroid()[axis];
                     });
    uint32_t l = build(ids, begin, mid);
    uint32_t r = build(ids, mid, end);
    nodes_[index].left = l;
    nodes_[index].right = r;
    return index;
}

void BoxTree::query(const Ray& ray, Real tmin, Real tmax,
                    std::vector<uint32_t>* out) const {
    if (nodes_.empty()) return;
    Vector3 inv(1 / ray.direction.x, 1 / ray.direction.y, 1 / ray.direction.z);
    int neg[3] = {inv.x < 0, inv.y < 0, inv.z < 0};
    uint32_t stack[64];
    int sp = 0;
    stack[sp++] = 0;
    while (sp > 0) {
        const Node& n = nodes_[stack[--sp]];
        Real te;
        if (!intersect_bounds(n.box, ray.origin, inv, neg, tmin, tmax, &te)) continue;
        if (n.count > 0) {
            for (uint32_t k = n.first; k < n.first + n.count; ++k)
                if (n.count == 1 || intersect_bounds(boxes_[ids_[k]], ray.origin, inv,
                                                     neg, tmin, tmax, &te))
                    out->push_back(ids_[k]);
        } else {
            stack[sp++] = n.left;
            stack[sp++] = n.right;
        }
    }
}

}  // namespace snell
