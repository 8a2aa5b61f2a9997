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
    reorder_by_first_use(&leaf_prims_, &prims_);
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

// Parametric front-to-back traversal (Revelles, Urena and Lastra 2000, "An efficient
// parametric algorithm for octree traversal"): the ray is mirrored so that its direction
// is non-negative; a node's children are then visited in the order the ray meets them,
// found from the t at which it crosses the node's three mid-planes.
namespace {

// Child numbering of the paper (x is bit 2, y bit 1, z bit 0) to ours (x bit 0, y bit 1,
// z bit 2).
constexpr uint32_t kOurs[8] = {0, 4, 2, 6, 1, 5, 3, 7};

int first_child(Real tx0, Real ty0, Real tz0, Real txm, Real tym, Real tzm) {
    int c = 0;
    if (tx0 > ty0 && tx0 > tz0) {  // enters through a yz face
        if (tym < tx0) c |= 2;
        if (tzm < tx0) c |= 1;
    } else if (ty0 > tz0) {  // through an xz face
        if (txm < ty0) c |= 4;
        if (tzm < ty0) c |= 1;
    } else {  // through an xy face
        if (txm < tz0) c |= 4;
        if (tym < tz0) c |= 2;
    }
    return c;
}

int next_child(Real tx, int x, Real ty, int y, Real tz, int z) {
    if (tx < ty && tx < tz) return x;
    return ty < tz ? y : z;
}

}  // namespace

template <bool kAnyHit>
struct Octree::Walker {
    const Octree& tree;
    const RayContext& rc;
    Mailbox& mail;
    Real tmin, tmax;
    ShapeHit* hit;
    bool found;
    uint32_t mirror;  // the paper's `a`
    Point3 o;         // the mirrored origin
    Vector3 d;        // the mirrored direction, all components >= 0

    // Returns true to stop (an any-hit query found one).
    bool visit(uint32_t node, Real tx0, Real ty0, Real tz0, Real tx1, Real ty1,
               Real tz1) {
        if (tx1 < tmin || ty1 < tmin || tz1 < tmin) return false;
        if (tx0 > tmax || ty0 > tmax || tz0 > tmax) return false;  // past the closest hit
        const Node& n = tree.nodes_[node];
        if (n.count != kInterior) {
            for (uint32_t k = n.first; k < n.first + n.count; ++k) {
                uint32_t i = tree.leaf_prims_[k];
                if (!mail.first_visit(i)) continue;
                if (test_primitives<kAnyHit>(tree.shapes_, &tree.prims_[i], 1, rc, tmin,
                                             &tmax, hit, found)) {
                    if (kAnyHit) return true;
                    found = true;
                }
            }
            return false;
        }
        // Mid-plane crossings; a direction component of 0 never crosses its mid-plane.
        Point3 mid = n.box.centroid();
        auto midt = [&](int a, Real t0, Real t1) {
            if (d[a] == 0) {
                Real m =
                    (mirror >> (2 - a)) & 1 ? n.box.lo[a] + n.box.hi[a] - mid[a] : mid[a];
                return o[a] < m ? kInfinity : -kInfinity;
            }
            return 0.5 * (t0 + t1);
        };
        Real txm = midt(0, tx0, tx1), tym = midt(1, ty0, ty1), tzm = midt(2, tz0, tz1);
        int c = first_child(tx0, ty0, tz0, txm, tym, tzm);
        while (c < 8) {
            uint32_t child = n.first + kOurs[c ^ mirror];
            bool stop = false;
            switch (c) {
                case 0:
                    stop = visit(child, tx0, ty0, tz0, txm, tym, tzm);
                    c = next_child(txm, 4, tym, 2, tzm, 1);
                    break;
                case 1:
                    stop = visit(child, tx0, ty0, tzm, txm, tym, tz1);
                    c = next_child(txm, 5, tym, 3, tz1, 8);
                    break;
                case 2:
                    stop = visit(child, tx0, tym, tz0, txm, ty1, tzm);
                    c = next_child(txm, 6, ty1, 8, tzm, 3);
                    break;
                case 3:
                    stop = visit(child, tx0, tym, tzm, txm, ty1, tz1);
                    c = next_child(txm, 7, ty1, 8, tz1, 8);
                    break;
                case 4:
                    stop = visit(child, txm, ty0, tz0, tx1, tym, tzm);
                    c = next_child(tx1, 8, tym, 6, tzm, 5);
                    break;
                case 5:
                    stop = visit(child, txm, ty0, tzm, tx1, tym, tz1);
                    c = next_child(tx1, 8, tym, 7, tz1, 8);
                    break;
                case 6:
                    stop = visit(child, txm, tym, tz0, tx1, ty1, tzm);
                    c = next_child(tx1, 8, ty1, 8, tzm, 7);
                    break;
                default:
                    stop = visit(child, txm, tym, tzm, tx1, ty1, tz1);
                    c = 8;
                    break;
            }
            if (stop) return true;
        }
        return false;
    }
};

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
    const Bounds3& box = nodes_[0].box;
    Walker<kAnyHit> w{*this, rc,    *mail, tmin,       tmax,
                      hit,   found, 0,     ray.origin, ray.direction};
    Real t0[3], t1[3];
    for (int a = 0; a < 3; ++a) {
        if (w.d[a] < 0) {  // mirror about the root's centre
            w.o[a] = box.lo[a] + box.hi[a] - w.o[a];
            w.d[a] = -w.d[a];
            w.mirror |= 4u >> a;
        }
        if (w.d[a] == 0) {
            bool inside = w.o[a] >= box.lo[a] && w.o[a] <= box.hi[a];
            t0[a] = inside ? -kInfinity : kInfinity;
            t1[a] = inside ? kInfinity : -kInfinity;
        } else {
            Real inv = 1 / w.d[a];
            t0[a] = (box.lo[a] - w.o[a]) * inv;
            t1[a] = (box.hi[a] - w.o[a]) * inv;
        }
    }
    bool stop = w.visit(0, t0[0], t0[1], t0[2], t1[0], t1[1], t1[2]);
    return stop || w.found;
}

bool Octree::intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    return traverse<false>(ray, tmin, tmax, hit);
}

bool Octree::occluded(const Ray& ray, Real tmin, Real tmax) const {
    ShapeHit h;
    return traverse<true>(ray, tmin, tmax, &h);
}

}  // namespace snell
