#include "snell/accel/bvh.h"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numeric>

#include "snell/accel/batch.h"
#include "snell/accel/cpu.h"
#include "snell/util/fork_join.h"

namespace snell {
namespace {

constexpr int kBins = 32;
constexpr uint32_t kMaxLeaf = 8;
// Leaves are tested four primitives at a time (Batch): the surface-area heuristic counts
// a leaf's triangles in batches of four, as Embree does for its four-triangle leaves, and
// its other primitives (spheres, patches, ...) one by one, since each is its own test.
constexpr Real leaf_cost(uint32_t n, uint32_t triangles) {
    return (triangles + 3) / 4 + (n - triangles);
}
constexpr Real kTraversalCost = 1.0;       // relative to testing one batch of primitives
constexpr uint32_t kParallelGrain = 4096;  // subtrees smaller than this build serially
constexpr int kMaxSahDepth = 48;

// v rounded to float toward +inf or -inf (the next float by its bits, without the
// library call: the traversal rounds every ray's origin both ways).
float round_up(double v) {
    float f = static_cast<float>(v);
    if (!(f < v)) return f;  // exact, rounded up already, or NaN
    if (f == 0) return std::numeric_limits<float>::denorm_min();
    uint32_t b = std::bit_cast<uint32_t>(f);
    return std::bit_cast<float>(f > 0 ? b + 1 : b - 1);
}
float round_down(double v) { return -round_up(-v); }

// Folds add(i, acc) over [begin, end), in parallel for long ranges (merging partial
// results with join; `init` is the identity); for the builder's unions and counts the
// result does not depend on how the range was split.
template <class T, class Add, class Join>
T reduce_range(uint32_t begin, uint32_t end, T init, Add add, Join join) {
    constexpr uint32_t kParallelRange = 1u << 16;
    if (end - begin < kParallelRange) {
        for (uint32_t i = begin; i < end; ++i) add(i, init);
        return init;
    }
    // Fixed chunks, joined in order: the result cannot depend on the schedule.
    constexpr uint32_t kChunk = kParallelRange / 4;
    const uint32_t chunks = (end - begin + kChunk - 1) / kChunk;
    std::vector<T> part(chunks, init);
    ForkJoin fj;
    tbb::parallel_for(uint32_t(0), chunks, [&](uint32_t k) {
        ForkJoin::Task task;
        uint32_t b = begin + k * kChunk, e = std::min(end, b + kChunk);
        for (uint32_t i = b; i < e; ++i) add(i, part[k]);
    });
    fj.joined();
    T acc = part[0];
    for (uint32_t k = 1; k < chunks; ++k) acc = join(acc, part[k]);
    return acc;
}

// The builder: works on ranges of an index array, so that subtrees are independent.
// A subtree of n primitives rooted at interior node `base` owns the node indices
// [base, base + n - 1): its left subtree starts at base + 1, its right one at base + nl.
// The layout is thus fixed by the input alone; `used` marks the interior nodes written,
// and the collapse reaches them from the root, so unused indices are never read.
struct Builder {
    const HugeVector<Bounds3>& bounds;
    const HugeVector<FlatPrim>& prims;
    HugeVector<Point3> centroids;
    HugeVector<uint32_t> order;
    HugeVector<Bvh::Node> nodes;
    HugeVector<uint8_t> used;

    Builder(const HugeVector<Bounds3>& b, const HugeVector<FlatPrim>& p)
        : bounds(b), prims(p) {
        centroids.resize(b.size());
        for (size_t i = 0; i < b.size(); ++i) centroids[i] = b[i].centroid();
        order.resize(b.size());
        std::iota(order.begin(), order.end(), 0u);
        nodes.resize(b.size());
        used.assign(b.size(), 0);
    }

    // Builds [begin, end) and returns the child record that refers to it.
    Bvh::Child build(uint32_t begin, uint32_t end, uint32_t base, int depth,
                     Bounds3* box_out) {
        uint32_t n = end - begin;
        struct Boxes {
            Bounds3 box, cbox;
            uint32_t triangles = 0;
        };
        // Bounds are unions (exact in any order), so a parallel sum gives the same boxes
        // as a serial one.
        Boxes both = reduce_range(
            begin, end, Boxes{},
            [&](uint32_t i, Boxes& acc) {
                acc.box.extend(bounds[order[i]]);
                acc.cbox.extend(centroids[order[i]]);
                acc.triangles += prims[order[i]].is_triangle;
            },
            [](Boxes a, const Boxes& b) {
                a.box.extend(b.box);
                a.cbox.extend(b.cbox);
                a.triangles += b.triangles;
                return a;
            });
        const Bounds3 &box = both.box, &cbox = both.cbox;
        *box_out = box;
        uint32_t mid = split(begin, end, box, cbox, both.triangles, depth);
        if (mid == begin) return {begin, n};  // a leaf
        Bvh::Node& node = nodes[base];
        used[base] = 1;
        Bounds3 lb, rb;
        Bvh::Child l, r;
        uint32_t nl = mid - begin;
        if (n >= kParallelGrain) {
            tbb::task_group g;
            ForkJoin fj;
            g.run([&] {
                ForkJoin::Task task;
                l = build(begin, mid, base + 1, depth + 1, &lb);
            });
            r = build(mid, end, base + nl, depth + 1, &rb);
            g.wait();
            fj.joined();
        } else {
            l = build(begin, mid, base + 1, depth + 1, &lb);
            r = build(mid, end, base + nl, depth + 1, &rb);
        }
        const Bounds3* cb[2] = {&lb, &rb};
        for (int c = 0; c < 2; ++c)
            for (int a = 0; a < 3; ++a) {
                node.lo[a][c] = round_down(cb[c]->lo[a]);
                node.hi[a][c] = round_up(cb[c]->hi[a]);
            }
        node.child[0] = l;
        node.child[1] = r;
        return {base, 0};
    }

    // Where to split [begin, end) (partitioning it), or begin for a leaf.
    uint32_t split(uint32_t begin, uint32_t end, const Bounds3& box, const Bounds3& cbox,
                   uint32_t triangles, int depth) {
        uint32_t n = end - begin;
        if (n <= 1) return begin;
        int axis = cbox.max_extent();
        Real lo = cbox.lo[axis], extent = cbox.hi[axis] - lo;
        if (!(extent > 0)) {
            // Coincident centroids: no spatial split helps; halve big lists.
            return n <= kMaxLeaf ? begin : begin + n / 2;
        }
        if (depth >= kMaxSahDepth) {
            // Degenerate SAH splits could make the tree as deep as it is wide: past this
            // depth, split at the object median, so the depth stays below 80.
            uint32_t mid = begin + n / 2;
            std::nth_element(order.begin() + begin, order.begin() + mid,
                             order.begin() + end, [&](uint32_t a, uint32_t b) {
                                 return centroids[a][axis] < centroids[b][axis];
                             });
            return mid;
        }
        struct Bin {
            Bounds3 b;
            uint32_t count = 0, triangles = 0;
        };
        using Bins = std::array<Bin, kBins>;
        Real scale = kBins / extent;
        auto bin_of = [&](uint32_t i) {
            int b = static_cast<int>((centroids[i][axis] - lo) * scale);
            return std::clamp(b, 0, kBins - 1);
        };
        Bins bins = reduce_range(
            begin, end, Bins{},
            [&](uint32_t i, Bins& acc) {
                Bin& bin = acc[bin_of(order[i])];
                bin.b.extend(bounds[order[i]]);
                ++bin.count;
                bin.triangles += prims[order[i]].is_triangle;
            },
            [](Bins a, const Bins& b) {
                for (int k = 0; k < kBins; ++k) {
                    a[k].b.extend(b[k].b);
                    a[k].count += b[k].count;
                    a[k].triangles += b[k].triangles;
                }
                return a;
            });
        std::array<Real, kBins - 1> cost;
        Bounds3 acc;
        uint32_t cnt = 0, tris = 0;
        for (int i = 0; i < kBins - 1; ++i) {
            acc.extend(bins[i].b);
            cnt += bins[i].count;
            tris += bins[i].triangles;
            cost[i] = leaf_cost(cnt, tris) * acc.surface_area();
        }
        acc = Bounds3();
        cnt = tris = 0;
        for (int i = kBins - 1; i > 0; --i) {
            acc.extend(bins[i].b);
            cnt += bins[i].count;
            tris += bins[i].triangles;
            cost[i - 1] += leaf_cost(cnt, tris) * acc.surface_area();
        }
        int best =
            static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
        Real area = box.surface_area();
        Real here = leaf_cost(n, triangles);
        Real split_cost = kTraversalCost + (area > 0 ? cost[best] / area : here);
        if (n <= kMaxLeaf && split_cost >= here) return begin;
        auto it = std::partition(order.begin() + begin, order.begin() + end,
                                 [&](uint32_t i) { return bin_of(i) <= best; });
        uint32_t mid = static_cast<uint32_t>(it - order.begin());
        if (mid == begin || mid == end) return n <= kMaxLeaf ? begin : begin + n / 2;
        return mid;
    }
};

// The per-ray part of the node test, in float: the reciprocal direction, for each axis
// the byte offsets in a node of the bound met first (near) and last (far), and the
// origin rounded twice to float, toward the side that can only make a slab's entry
// earlier (o_near) and its exit later (o_far). With the boxes rounded outward at the
// build, the exact slab distances from these float origins bracket the exact ones from
// the double origin, so only the rounding of the float operations is left (see boxes).
//
// Distances are measured in units of `scale` (a power of two, 1 for every ordinary ray):
// a ray whose reciprocal direction times the distances involved would overflow a float
// (a direction component of 1e-100, say) has its box distances scaled down, exactly, so
// that every entry and exit stays finite; the traversal scales the clip interval and the
// pushed entries alike.
struct BoxRay {
    float o_near[3], o_far[3], inv[3];
    uint32_t near_off[3], far_off[3];
    Real scale = 1;              // box distances are t * scale
    float slack_abs = 0x1p-80f;  // the absolute widening of entries and exits
    // `extent`: the largest coordinate magnitude of the tree's boxes.
    BoxRay(const Point3& origin, const Vector3& inv_dir, const int* neg, Real extent) {
        // (Largest finite |inv|) * (the largest |box - origin|) must stay below 2^120.
        Real inv_max = 0, o_max = 0;
        for (int a = 0; a < 3; ++a) {
            if (std::fabs(inv_dir[a]) < kInfinity)
                inv_max = std::max(inv_max, std::fabs(inv_dir[a]));
            o_max = std::max(o_max, std::fabs(origin[a]));
        }
        const Real reach = o_max + extent;  // bounds every |box - origin|
        const Real product = inv_max * reach;
        if (!(product <= 0x1p120) && reach > 0 && reach < kInfinity) {
            // The exponents add up (the product itself may overflow): 2^e > product.
            int e = std::ilogb(inv_max) + std::ilogb(reach) + 2;
            scale = std::ldexp(1.0, 120 - std::min(e, 2000));
        }
        // A reciprocal scaled into the subnormal floats is off by up to 2^-150 (not
        // by a relative bound), so a distance by up to reach * 2^-150: that much (with a
        // margin) is added to the absolute widening.
        slack_abs =
            std::max(0x1p-80f, static_cast<float>(std::min(reach * 0x1p-148, 1e30)));
        for (int a = 0; a < 3; ++a) {
            inv[a] = static_cast<float>(inv_dir[a] * scale);
            // inv >= 0: a larger origin gives an earlier entry (lo - o) * inv.
            o_near[a] = neg[a] ? round_down(origin[a]) : round_up(origin[a]);
            o_far[a] = neg[a] ? round_up(origin[a]) : round_down(origin[a]);
            uint32_t lo = static_cast<uint32_t>(offsetof(Bvh::WideNode, lo)) +
                          static_cast<uint32_t>(a * Bvh::kWidth * sizeof(float));
            uint32_t hi = static_cast<uint32_t>(offsetof(Bvh::WideNode, hi)) +
                          static_cast<uint32_t>(a * Bvh::kWidth * sizeof(float));
            near_off[a] = neg[a] ? hi : lo;
            far_off[a] = neg[a] ? lo : hi;
        }
    }
    const float* near(const Bvh::WideNode& nd, int a) const {
        return reinterpret_cast<const float*>(reinterpret_cast<const char*>(&nd) +
                                              near_off[a]);
    }
    const float* far(const Bvh::WideNode& nd, int a) const {
        return reinterpret_cast<const float*>(reinterpret_cast<const char*>(&nd) +
                                              far_off[a]);
    }
};

// Slab tests of a node's children in float, eight children per AVX2 instruction (Ize,
// "Robust BVH ray traversal", JCGT 2013, adapted to a double-precision ray). Per axis
// the entry is (near - o_near) * inv and the exit (far - o_far) * inv: three roundings
// each (the reciprocal's, the difference's, the product's), so each lies within
// gamma(3) = 3u / (1 - 3u) (u = 2^-24) of its exact value relative to itself, or within
// 2^-150 times the difference where the reciprocal is subnormal. Entries and exits are
// clipped to [tmin, tmax] by max and min, and then the running entry a becomes
// a - (|a| g + e) and the exit b becomes b + (|b| g + e), with g = 2^-21 (covering
// gamma(3) and the correction's own roundings) and e = BoxRay::slack_abs, at least
// 2^-80 and at least reach * 2^-148, where reach bounds every |box - origin| (covering a
// reciprocal rounded in the subnormal range; box distances are below 2^120 by BoxRay's
// scale). Both corrections are
// increasing in a and b, so applying them after the max and min is the same as applying
// them per axis: a child the exact ray reaches within [tmin, tmax] is never rejected. A
// NaN (an axis-parallel ray on a slab plane, 0 * inf) keeps the running bound (maxps and
// minps return their second operand then), and an infinite a or b becomes NaN and
// fails the test, as the exact slab test would. Returns the entered children as a bit
// mask and their (lowered) entry distances in t0; every version computes the same
// figures (no FMA).
constexpr float kBoxSlack = 0x1p-21f;

struct IsaScalar : BaselineTriangles {
    static unsigned boxes(const Bvh::WideNode& nd, const BoxRay& r, float tmin,
                          float tmax, float t0[Bvh::kWidth]) {
        unsigned mask = 0;
        for (int c = 0; c < Bvh::kWidth; ++c) {
            float a = tmin, b = tmax;
            for (int ax = 0; ax < 3; ++ax) {
                float tn = (r.near(nd, ax)[c] - r.o_near[ax]) * r.inv[ax];
                float tf = (r.far(nd, ax)[c] - r.o_far[ax]) * r.inv[ax];
                a = tn > a ? tn : a;
                b = tf < b ? tf : b;
            }
            a = a - (std::fabs(a) * kBoxSlack + r.slack_abs);
            b = b + (std::fabs(b) * kBoxSlack + r.slack_abs);
            t0[c] = a;
            mask |= unsigned(a <= b) << c;
        }
        return mask;
    }
};

#ifdef __SSE2__
struct IsaSse2 : BaselineTriangles {
    [[gnu::always_inline]] static unsigned boxes(const Bvh::WideNode& nd, const BoxRay& r,
                                                 float tmin, float tmax,
                                                 float t0[Bvh::kWidth]) {
        unsigned mask = 0;
        const __m128 slack = _mm_set1_ps(kBoxSlack), abs = _mm_set1_ps(r.slack_abs);
        const __m128 sign = _mm_set1_ps(-0.0f);
        for (int g = 0; g < Bvh::kWidth; g += 4) {
            __m128 a = _mm_set1_ps(tmin), b = _mm_set1_ps(tmax);
            for (int ax = 0; ax < 3; ++ax) {
                __m128 inv = _mm_set1_ps(r.inv[ax]);
                __m128 n = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(r.near(nd, ax) + g),
                                                 _mm_set1_ps(r.o_near[ax])),
                                      inv);
                __m128 f = _mm_mul_ps(
                    _mm_sub_ps(_mm_load_ps(r.far(nd, ax) + g), _mm_set1_ps(r.o_far[ax])),
                    inv);
                a = _mm_max_ps(n, a);
                b = _mm_min_ps(f, b);
            }
            a = _mm_sub_ps(a, _mm_add_ps(_mm_mul_ps(_mm_andnot_ps(sign, a), slack), abs));
            b = _mm_add_ps(b, _mm_add_ps(_mm_mul_ps(_mm_andnot_ps(sign, b), slack), abs));
            _mm_store_ps(t0 + g, a);
            mask |= unsigned(_mm_movemask_ps(_mm_cmple_ps(a, b))) << g;
        }
        return mask;
    }
};
#endif

#if SNELL_X86_DISPATCH
// The same, all eight children in one AVX2 register per figure.
struct IsaAvx2 : Avx2Triangles {
    [[gnu::target("avx2")]] static unsigned boxes(const Bvh::WideNode& nd,
                                                  const BoxRay& r, float tmin, float tmax,
                                                  float t0[Bvh::kWidth]) {
        static_assert(Bvh::kWidth == 8);
        const __m256 slack = _mm256_set1_ps(kBoxSlack), abs = _mm256_set1_ps(r.slack_abs);
        const __m256 sign = _mm256_set1_ps(-0.0f);
        __m256 a = _mm256_set1_ps(tmin), b = _mm256_set1_ps(tmax);
        for (int ax = 0; ax < 3; ++ax) {
            __m256 inv = _mm256_set1_ps(r.inv[ax]);
            __m256 n = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(r.near(nd, ax)),
                                                   _mm256_set1_ps(r.o_near[ax])),
                                     inv);
            __m256 f = _mm256_mul_ps(
                _mm256_sub_ps(_mm256_load_ps(r.far(nd, ax)), _mm256_set1_ps(r.o_far[ax])),
                inv);
            a = _mm256_max_ps(n, a);
            b = _mm256_min_ps(f, b);
        }
        a = _mm256_sub_ps(
            a, _mm256_add_ps(_mm256_mul_ps(_mm256_andnot_ps(sign, a), slack), abs));
        b = _mm256_add_ps(
            b, _mm256_add_ps(_mm256_mul_ps(_mm256_andnot_ps(sign, b), slack), abs));
        _mm256_store_ps(t0, a);
        return unsigned(_mm256_movemask_ps(_mm256_cmp_ps(a, b, _CMP_LE_OQ)));
    }
};
#endif

}  // namespace

Bvh::Bvh(const std::vector<const Shape*>& shapes) : shapes_(shapes) {
#if SNELL_X86_DISPATCH
    avx2_ = cpu_has_avx2();
#endif
    PrimitiveSet set(shapes);
    unbounded_ = std::move(set.unbounded);
    if (set.bounded.empty()) return;
    Builder b(set.bounds, set.bounded);
    root_ = b.build(0, static_cast<uint32_t>(set.bounded.size()), 0, 0, &root_bounds_);
    for (int a = 0; a < 3; ++a)
        extent_ = std::max(
            {extent_, std::fabs(root_bounds_.lo[a]), std::fabs(root_bounds_.hi[a])});
    // The primitives of a binary leaf are set.bounded[b.order[index .. index + count)].
    LeafPrims leaf_prims{set.bounded, b.order};
    // Room for the wide tree: at most one wide node per binary interior node, and the
    // batches of every leaf (growing the vectors instead costs a third of the build).
    size_t interior = 0, batches = 0;
    for (size_t i = 0; i < b.used.size(); ++i) {
        if (!b.used[i]) continue;
        ++interior;
        for (const Child& ch : b.nodes[i].child) batches += (ch.count + 3) / 4;
    }
    nodes_.reserve(interior);
    batches_.reserve(root_.count > 0 ? (root_.count + 3) / 4 : batches);
    // Collapse the binary tree into the wide one, depth first from the root, packing
    // each leaf into batches as it is met.
    root_ = root_.count == 0 ? Child{collapse(b.nodes, root_, leaf_prims), 0}
                             : make_leaf(root_, leaf_prims);
    nodes_.shrink_to_fit();
}

// Packs the primitives of a binary-tree leaf into batches of four.
Bvh::Child Bvh::make_leaf(const Child& c, const LeafPrims& leaf_prims) {
    Child out{static_cast<uint32_t>(batches_.size()), 0};
    for (uint32_t i = 0; i < c.count; i += 4) {
        Batch bt{};
        for (uint32_t lane = 0; lane < 4 && i + lane < c.count; ++lane)
            set_lane(&bt, static_cast<int>(lane),
                     leaf_prims.prims[leaf_prims.order[c.index + i + lane]]);
        batches_.push_back(bt);
        ++out.count;
    }
    return out;
}

// Gathers up to kWidth children for the node standing for binary child c: starting from
// c's two children, repeatedly opens the interior one with the largest surface area.
uint32_t Bvh::collapse(const HugeVector<Node>& bin, const Child& c,
                       const LeafPrims& leaf_prims) {
    struct Slot {
        Child child;
        Bounds3 box;
    };
    auto slots_of = [&](uint32_t index, Slot out[2]) {
        const Node& n = bin[index];
        for (int k = 0; k < 2; ++k) {
            out[k].child = n.child[k];
            out[k].box = Bounds3(Point3(n.lo[0][k], n.lo[1][k], n.lo[2][k]),
                                 Point3(n.hi[0][k], n.hi[1][k], n.hi[2][k]));
        }
    };
    Slot slots[kWidth];
    int count = 2;
    slots_of(c.index, slots);
    while (count < kWidth) {
        int best = -1;
        Real area = -1;
        for (int k = 0; k < count; ++k)
            if (slots[k].child.count == 0 && slots[k].box.surface_area() > area)
                best = k, area = slots[k].box.surface_area();
        if (best < 0) break;
        Slot pair[2];
        slots_of(slots[best].child.index, pair);
        slots[best] = pair[0];
        slots[count++] = pair[1];
    }
    uint32_t index = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back({});
    for (int k = 0; k < kWidth; ++k) {
        WideNode& n = nodes_[index];
        if (k >= count) {
            for (int a = 0; a < 3; ++a) n.lo[a][k] = INFINITY, n.hi[a][k] = -INFINITY;
            n.child[k] = {0, kEmptySlot};
            continue;
        }
        for (int a = 0; a < 3; ++a) {
            n.lo[a][k] = static_cast<float>(slots[k].box.lo[a]);
            n.hi[a][k] = static_cast<float>(slots[k].box.hi[a]);
        }
        Child ch = slots[k].child;
        // Both may reallocate nodes_.
        ch = ch.count == 0 ? Child{collapse(bin, ch, leaf_prims), 0}
                           : make_leaf(ch, leaf_prims);
        nodes_[index].child[k] = ch;
    }
    return index;
}

size_t Bvh::memory_bytes() const {
    return nodes_.size() * sizeof(WideNode) + batches_.size() * sizeof(Batch) +
           unbounded_.size() * sizeof(FlatPrim);
}

template <bool kAnyHit, class Isa>
inline bool Bvh::traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    RayContext rc(ray);
    bool found = test_primitives<kAnyHit>(shapes_, unbounded_.data(), unbounded_.size(),
                                          rc, tmin, &tmax, hit);
    if (kAnyHit && found) return true;
    if (batches_.empty()) return found;
    Real t_enter;
    if (!intersect_bounds(root_bounds_, ray.origin, rc.inv_dir, rc.dir_is_neg, tmin, tmax,
                          &t_enter))
        return found;
    const BoxRay boxray(ray.origin, rc.inv_dir, rc.dir_is_neg, extent_);
    const Real scale = boxray.scale, unscale = 1 / scale;  // powers of two: exact
    // The binary tree is below 80 deep (see kMaxSahDepth); each wide level pushes at
    // most kWidth - 1 entries and spans at least one binary level.
    constexpr int kStackSize = (kWidth - 1) * 80 + 1;
    struct Entry {
        Child child;
        float t;  // at most the exact entry distance, times boxray.scale
    };
    Entry stack[kStackSize];
    int sp = 0;
    Child cur = root_;
    const float tmin_f = round_down(tmin * scale);
    float tmax_f = round_up(tmax * scale);
    for (;;) {
        if (cur.count > 0) {
            bool narrowed = false;
            for (uint32_t k = cur.index; k < cur.index + cur.count; ++k)
                if (test_batch<kAnyHit, Isa>(shapes_, batches_[k], rc, tmin, &tmax, hit,
                                             found)) {
                    if (kAnyHit) return true;
                    found = narrowed = true;
                }
            if (narrowed) tmax_f = round_up(tmax * scale);
        } else {
            const WideNode& nd = nodes_[cur.index];
            // The children's references are read only after the boxes' test: start
            // their load now, beside the boxes', instead of after it.
            _mm_prefetch(reinterpret_cast<const char*>(nd.child), _MM_HINT_T0);
            alignas(32) float t0[kWidth];
            // Empty slots (boxes from +inf to -inf) are never entered.
            unsigned mask = Isa::boxes(nd, boxray, tmin_f, tmax_f, t0);
            if (mask != 0) {
                int k = std::countr_zero(mask);
                mask &= mask - 1;
                if (mask == 0) {  // one child entered: the common case, no sorting
                    cur = nd.child[k];
                    continue;
                }
                // The children entered, nearest first (an insertion sort of at most
                // four): the nearest is visited now, the others pushed farthest first.
                Entry entered[kWidth];
                entered[0] = {nd.child[k], t0[k]};
                int nh = 1;
                for (; mask != 0; mask &= mask - 1) {
                    k = std::countr_zero(mask);
                    Entry e{nd.child[k], t0[k]};
                    int j = nh++;
                    while (j > 0 && entered[j - 1].t > e.t)
                        entered[j] = entered[j - 1], --j;
                    entered[j] = e;
                }
                for (int j = nh - 1; j >= 1; --j) stack[sp++] = entered[j];
                cur = entered[0].child;
                continue;
            }
        }
        // Pop the next child whose entry still lies before the closest hit.
        for (;;) {
            if (sp == 0) return found;
            Entry e = stack[--sp];
            if (Real(e.t) * unscale <= tmax) {
                cur = e.child;
                break;
            }
        }
    }
}

#ifdef __SSE2__
using IsaBase = IsaSse2;
#else
using IsaBase = IsaScalar;
#endif

#if SNELL_X86_DISPATCH
// The traversal compiled for AVX2, everything it calls inlined into it.
template <bool kAnyHit>
[[gnu::target("avx2"), gnu::flatten]] bool Bvh::traverse_avx2(const Ray& ray, Real tmin,
                                                              Real tmax,
                                                              ShapeHit* hit) const {
    return traverse<kAnyHit, IsaAvx2>(ray, tmin, tmax, hit);
}
#endif

bool Bvh::intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    if (!traceable(ray)) return false;
#if SNELL_X86_DISPATCH
    if (avx2_) return traverse_avx2<false>(ray, tmin, tmax, hit);
#endif
    return traverse<false, IsaBase>(ray, tmin, tmax, hit);
}

bool Bvh::occluded(const Ray& ray, Real tmin, Real tmax) const {
    if (!traceable(ray)) return false;
    ShapeHit h;
#if SNELL_X86_DISPATCH
    if (avx2_) return traverse_avx2<true>(ray, tmin, tmax, &h);
#endif
    return traverse<true, IsaBase>(ray, tmin, tmax, &h);
}

}  // namespace snell
