#include "snell/accel/octree.h"

#include <algorithm>
#include <numeric>

#include "snell/accel/batch.h"
#include "snell/accel/cpu.h"
#include "snell/accel/mailbox.h"
#include "snell/accel/overlap.h"

namespace snell {

Octree::Octree(const std::vector<const Shape*>& shapes, int max_prims, int max_depth)
    : shapes_(shapes), avx2_(cpu_has_avx2()), mailbox_owner_(Mailbox::new_owner()) {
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
    root_box_ = Bounds3(c - h, c + h);
    nodes_.push_back({0, 0});
    std::vector<uint32_t> all(prims_.size());
    std::iota(all.begin(), all.end(), 0u);
    build(0, root_box_, std::move(all), set.bounds, 0, max_prims, max_depth);
    reorder_by_first_use(&leaf_prims_, &prims_);
}

void Octree::build(uint32_t node, const Bounds3& box, std::vector<uint32_t> prims,
                   const HugeVector<Bounds3>& bounds, int depth, int max_prims,
                   int max_depth) {
    auto make_leaf = [&] {
        nodes_[node].first = static_cast<uint32_t>(leaf_prims_.size());
        nodes_[node].count = static_cast<uint32_t>(prims.size());
        leaf_prims_.insert(leaf_prims_.end(), prims.begin(), prims.end());
    };
    if (prims.size() <= size_t(max_prims) || depth >= max_depth) return make_leaf();
    Point3 mid = box.centroid();
    std::vector<uint32_t> child_prims[8];
    size_t smallest_nonempty = prims.size(), nonempty = 0;
    for (int k = 0; k < 8; ++k) {
        Bounds3 cb;
        for (int a = 0; a < 3; ++a) {
            cb.lo[a] = (k >> a) & 1 ? mid[a] : box.lo[a];
            cb.hi[a] = (k >> a) & 1 ? box.hi[a] : mid[a];
        }
        for (uint32_t i : prims)
            if (primitive_overlaps(prims_[i], bounds[i], cb)) child_prims[k].push_back(i);
        if (!child_prims[k].empty()) {
            ++nonempty;
            smallest_nonempty = std::min(smallest_nonempty, child_prims[k].size());
        }
    }
    // Every non-empty child would hold all the primitives (they all straddle the centre):
    // splitting would only copy the list. Primitives that all fall into one child are
    // split further, deeper down.
    if (nonempty > 1 && smallest_nonempty == prims.size()) return make_leaf();
    prims.clear();
    prims.shrink_to_fit();
    uint32_t first = static_cast<uint32_t>(nodes_.size());
    nodes_[node].first = first;
    nodes_[node].count = kInterior;
    nodes_.resize(nodes_.size() + 8, {0, 0});
    mids_.push_back(mid);  // mids_[(first - 1) / 8]
    for (int k = 0; k < 8; ++k) {
        Bounds3 cb;
        for (int a = 0; a < 3; ++a) {
            cb.lo[a] = (k >> a) & 1 ? mid[a] : box.lo[a];
            cb.hi[a] = (k >> a) & 1 ? box.hi[a] : mid[a];
        }
        build(first + k, cb, std::move(child_prims[k]), bounds, depth + 1, max_prims,
              max_depth);
    }
}

size_t Octree::memory_bytes() const {
    return (prims_.size() + unbounded_.size()) * sizeof(FlatPrim) +
           nodes_.size() * sizeof(Node) + mids_.size() * sizeof(Point3) +
           leaf_prims_.size() * sizeof(uint32_t);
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

// Tests the primitives a leaf lists that this ray has not tested yet; true when an
// any-hit query has its answer.
template <bool kAnyHit, class Isa>
[[gnu::always_inline]] inline bool test_leaf(const std::vector<const Shape*>& shapes,
                                             const FlatPrim* prims, const uint32_t* refs,
                                             uint32_t count, Mailbox& mail,
                                             const RayContext& rc, Real tmin, Real* tmax,
                                             ShapeHit* hit, bool* found) {
    Candidates<kAnyHit, Isa> cand(shapes, rc, tmin, tmax, hit, found);
    for (uint32_t k = 0; k < count; ++k) {
        uint32_t i = refs[k];
        if (mail.first_visit(i) && cand.add(&prims[i])) return true;
    }
    return cand.finish();
}

#if SNELL_X86_DISPATCH
// The same, four candidates at a time in AVX2.
template <bool kAnyHit>
[[gnu::target("avx2"), gnu::flatten]] bool test_leaf_avx2(
    const std::vector<const Shape*>& shapes, const FlatPrim* prims, const uint32_t* refs,
    uint32_t count, Mailbox& mail, const RayContext& rc, Real tmin, Real* tmax,
    ShapeHit* hit, bool* found) {
    return test_leaf<kAnyHit, Avx2Triangles>(shapes, prims, refs, count, mail, rc, tmin,
                                             tmax, hit, found);
}
#endif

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

    // Returns true to stop: an any-hit query found one, or a closest-hit query found
    // the nearest.
    [[gnu::always_inline]] bool enter(uint32_t node, Real tx0, Real ty0, Real tz0,
                                      Real tx1, Real ty1, Real tz1) {
        if (tree.nodes_[node].count == 0) return false;            // an empty leaf
        if (tx1 < tmin || ty1 < tmin || tz1 < tmin) return false;  // behind the ray
        if (tx0 > tmax || ty0 > tmax || tz0 > tmax) return false;  // past the closest hit
        return visit(node, tx0, ty0, tz0, tx1, ty1, tz1);
    }

    bool visit(uint32_t node, Real tx0, Real ty0, Real tz0, Real tx1, Real ty1,
               Real tz1) {
        const Node n = tree.nodes_[node];
        if (n.count != kInterior) {
            const uint32_t* refs = tree.leaf_prims_.data() + n.first;
            bool answered;
#if SNELL_X86_DISPATCH
            if (tree.avx2_)
                answered =
                    test_leaf_avx2<kAnyHit>(tree.shapes_, tree.prims_.data(), refs,
                                            n.count, mail, rc, tmin, &tmax, hit, &found);
            else
#endif
                answered = test_leaf<kAnyHit, OneAtATime>(
                    tree.shapes_, tree.prims_.data(), refs, n.count, mail, rc, tmin,
                    &tmax, hit, &found);
            // Cells are visited front to back: a hit before this leaf's exit is the
            // nearest, and the whole walk can stop.
            return answered || (found && tmax <= std::min({tx1, ty1, tz1}));
        }
        // Mid-plane crossings. A direction component of 0 never crosses its mid-plane;
        // the side the ray lies on then comes from the node's stored centre (such an
        // axis is never mirrored).
        auto midt = [&](int a, Real t0, Real t1) {
            if (d[a] == 0)
                return o[a] < tree.mids_[(n.first - 1) / 8][a] ? kInfinity : -kInfinity;
            return 0.5 * (t0 + t1);
        };
        Real txm = midt(0, tx0, tx1), tym = midt(1, ty0, ty1), tzm = midt(2, tz0, tz1);
        int c = first_child(tx0, ty0, tz0, txm, tym, tzm);
        while (c < 8) {
            uint32_t child = n.first + kOurs[c ^ mirror];
            bool stop = false;
            switch (c) {
                case 0:
                    stop = enter(child, tx0, ty0, tz0, txm, tym, tzm);
                    c = next_child(txm, 4, tym, 2, tzm, 1);
                    break;
                case 1:
                    stop = enter(child, tx0, ty0, tzm, txm, tym, tz1);
                    c = next_child(txm, 5, tym, 3, tz1, 8);
                    break;
                case 2:
                    stop = enter(child, tx0, tym, tz0, txm, ty1, tzm);
                    c = next_child(txm, 6, ty1, 8, tzm, 3);
                    break;
                case 3:
                    stop = enter(child, tx0, tym, tzm, txm, ty1, tz1);
                    c = next_child(txm, 7, ty1, 8, tz1, 8);
                    break;
                case 4:
                    stop = enter(child, txm, ty0, tz0, tx1, tym, tzm);
                    c = next_child(tx1, 8, tym, 6, tzm, 5);
                    break;
                case 5:
                    stop = enter(child, txm, ty0, tzm, tx1, tym, tz1);
                    c = next_child(tx1, 8, tym, 7, tz1, 8);
                    break;
                case 6:
                    stop = enter(child, txm, tym, tz0, tx1, ty1, tzm);
                    c = next_child(tx1, 8, ty1, 8, tzm, 7);
                    break;
                default:
                    stop = enter(child, txm, tym, tzm, tx1, ty1, tz1);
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
    if (!intersect_bounds(root_box_, ray.origin, rc.inv_dir, rc.dir_is_neg, tmin, tmax,
                          &t_root))
        return found;
    Mailbox::Scope mail(mailbox_owner_, prims_.size());
    const Bounds3& box = root_box_;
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
    bool stop = w.enter(0, t0[0], t0[1], t0[2], t1[0], t1[1], t1[2]);
    return stop || w.found;
}

bool Octree::intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    if (!traceable(ray)) return false;
    return traverse<false>(ray, tmin, tmax, hit);
}

bool Octree::occluded(const Ray& ray, Real tmin, Real tmax) const {
    if (!traceable(ray)) return false;
    ShapeHit h;
    return traverse<true>(ray, tmin, tmax, &h);
}

}  // namespace snell
