#include "snell/accel/octree.h"

#include <algorithm>
#include <numeric>

#include "snell/accel/mailbox.h"

namespace snell {

Octree::Octree(const std::vector<const Shape*>& shapes, int max_prims, int max_depth)
    : shapes_(shapes), mailbox_owner_(Mailbox::new_owner()) {
    PrimitiveSet set(shapes);
    prims_ = std::move(set.bounded);
    unbounded_ = std::move(set.unbounded);
    if (prims_.empty()) return;
    Bounds3 root;
    for (const Bounds3& b : set.bounds) root.extend(b);
    // A cube, so that children stay cubes.
    Vector3 d = root.diagonal();
    double side = std::max({d.x, d.y, d.z});
    side += 1e-9 * (root.max_abs() + side);
    Point3 c = root.centroid();
    Vector3 h(side / 2, side / 2, side / 2);
    nodes_.push_back({{c - h, c + h}, 0, 0});
    std::vector<uint32_t> all(prims_.size());
    std::iota(all.begin(), all.end(), 0u);
    build(0, std::move(all), set.bounds, 0, max_prims, max_depth);
}

void Octree::build(uint32_t node, std::vector<uint32_t> prims,
                   const std::vector<Bounds3>& bounds, int depth, int max_prims,
                   int max_depth) {
    auto make_leaf = [&] {
        nodes_[node].first = static_cast<uint32_t>(leaf_prims_.size());
        nodes_[node].count = static_cast<uint32_t>(prims.size());
        leaf_prims_.insert(leaf_prims_.end(), prims.begin(), prims.end());
    };
    if (prims.size() <= size_t(max_prims) || depth >= max_depth) return make_leaf();
    Bounds3 box = nodes_[node].box;
    Point3 mid = box.centroid();
    std::vector<uint32_t> child_prims[8];
    size_t largest = 0;
    for (int k = 0; k < 8; ++k) {
        Bounds3 cb;
        for (int a = 0; a < 3; ++a) {
            cb.lo[a] = (k >> a) & 1 ? mid[a] : box.lo[a];
            cb.hi[a] = (k >> a) & 1 ? box.hi[a] : mid[a];
        }
        for (uint32_t i : prims) {
            const Bounds3& b = bounds[i];
            if (b.lo.x <= cb.hi.x && b.hi.x >= cb.lo.x && b.lo.y <= cb.hi.y &&
                b.hi.y >= cb.lo.y && b.lo.z <= cb.hi.z && b.hi.z >= cb.lo.z)
                child_prims[k].push_back(i);
        }
        largest = std::max(largest, child_prims[k].size());
    }
    // Primitives that overlap every child: splitting would not help.
    if (largest == prims.size()) return make_leaf();
    prims.clear();
    prims.shrink_to_fit();
    uint32_t first = static_cast<uint32_t>(nodes_.size());
    nodes_[node].first = first;
    nodes_[node].count = kInterior;
    for (int k = 0; k < 8; ++k) {
        Bounds3 cb;
        for (int a = 0; a < 3; ++a) {
            cb.lo[a] = (k >> a) & 1 ? mid[a] : box.lo[a];
            cb.hi[a] = (k >> a) & 1 ? box.hi[a] : mid[a];
        }
        nodes_.push_back({cb, 0, 0});
    }
    for (int k = 0; k < 8; ++k)
        build(first + k, std::move(child_prims[k]), bounds, depth + 1, max_prims,
              max_depth);
}

size_t Octree::memory_bytes() const {
    return (prims_.size() + unbounded_.size()) * sizeof(FlatPrim) +
           nodes_.size() * sizeof(Node) + leaf_prims_.size() * sizeof(uint32_t);
}

template <bool kAnyHit>
bool Octree::traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    RayContext rc(ray);
    bool found = test_primitives<kAnyHit>(shapes_, unbounded_.data(), unbounded_.size(),
                                          rc, tmin, &tmax, hit);
    if ((kAnyHit && found) || prims_.empty()) return found;
    Real t_root;
    if (!intersect_bounds(nodes_[0].box, ray.origin, rc.inv_dir, rc.dir_is_neg, tmin,
                          tmax, &t_root))
        return found;
    Mailbox::Scope mail(mailbox_owner_, prims_.size());
    struct Entry {
        uint32_t node;
        Real t;
    };
    Entry stack[8 * 64];
    int sp = 0;
    stack[sp++] = {0, t_root};
    while (sp > 0) {
        Entry e = stack[--sp];
        if (e.t > tmax) continue;  // entered past the closest hit
        const Node& n = nodes_[e.node];
        if (n.count != kInterior) {
            for (uint32_t k = n.first; k < n.first + n.count; ++k) {
                uint32_t i = leaf_prims_[k];
                if (!mail->first_visit(i)) continue;
                if (test_primitives<kAnyHit>(shapes_, &prims_[i], 1, rc, tmin, &tmax, hit,
                                             found)) {
                    if (kAnyHit) return true;
                    found = true;
                }
            }
            continue;
        }
        // Children the ray enters, pushed far to near so the nearest is visited first.
        Entry hits[8];
        int nh = 0;
        for (uint32_t k = 0; k < 8; ++k) {
            Real t;
            if (intersect_bounds(nodes_[n.first + k].box, ray.origin, rc.inv_dir,
                                 rc.dir_is_neg, tmin, tmax, &t))
                hits[nh++] = {n.first + k, t};
        }
        for (int k = 1; k < nh; ++k)  // insertion sort of at most 8, farthest first
            for (int j = k; j > 0 && hits[j - 1].t < hits[j].t; --j)
                std::swap(hits[j - 1], hits[j]);
        for (int k = 0; k < nh; ++k) stack[sp++] = hits[k];
    }
    return found;
}

bool Octree::intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    return traverse<false>(ray, tmin, tmax, hit);
}

bool Octree::occluded(const Ray& ray, Real tmin, Real tmax) const {
    ShapeHit h;
    return traverse<true>(ray, tmin, tmax, &h);
}

}  // namespace snell
