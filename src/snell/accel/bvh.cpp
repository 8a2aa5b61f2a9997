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

float round_down(double v) {
    float f = static_cast<float>(v);
    return f > v ? std::nextafter(f, -INFINITY) : f;
}
float round_up(double v) {
    float f = static_cast<float>(v);
    return f < v ? std::nextafter(f, INFINITY) : f;
}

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

// The per-ray part of the node test: origin, reciprocal direction, and for each axis
// which of a node's two bounds is met first.
struct BoxRay {
    Real o[3], inv[3];
    int near[3];  // 0: lo is near, 1: hi is near
    BoxRay(const Point3& origin, const Vector3& inv_dir, const int* neg) {
        for (int a = 0; a < 3; ++a)
            o[a] = origin[a], inv[a] = inv_dir[a], near[a] = neg[a];
    }
};

// Slab tests of a node's children, in double from the float boxes: entry and exit
// distances clipped to [tmin, tmax]; a child is entered when t0 <= t1. The exit is
// widened by a few ulps so that rounding never rejects a box the ray touches, and a NaN
// (an axis-parallel ray on a slab plane) keeps the running bound. Returns the entered
// children as a bit mask and their entry distances in t0. Every version computes the
// same figures with the same operations.
constexpr Real kWiden = 1 + 4 * std::numeric_limits<Real>::epsilon();

struct IsaScalar : BaselineTriangles {
    static unsigned boxes(const Bvh::WideNode& nd, const BoxRay& r, Real tmin, Real tmax,
                          Real t0[Bvh::kWidth]) {
        unsigned mask = 0;
        for (int c = 0; c < Bvh::kWidth; ++c) {
            Real a = tmin, b = tmax;
            for (int ax = 0; ax < 3; ++ax) {
                Real lo = r.near[ax] ? nd.hi[ax][c] : nd.lo[ax][c];
                Real hi = r.near[ax] ? nd.lo[ax][c] : nd.hi[ax][c];
                Real tn = (lo - r.o[ax]) * r.inv[ax],
                     tf = (hi - r.o[ax]) * r.inv[ax] * kWiden;
                a = tn > a ? tn : a;
                b = tf < b ? tf : b;
            }
            t0[c] = a;
            mask |= unsigned(a <= b) << c;
        }
        return mask;
    }
};

#ifdef __SSE2__
struct IsaSse2 : BaselineTriangles {
    [[gnu::always_inline]] static unsigned boxes(const Bvh::WideNode& nd, const BoxRay& r,
                                                 Real tmin, Real tmax,
                                                 Real t0[Bvh::kWidth]) {
        unsigned mask = 0;
        const __m128d widen = _mm_set1_pd(kWiden);
        for (int g = 0; g < Bvh::kWidth; g += 4) {
            __m128d a01 = _mm_set1_pd(tmin), a23 = a01, b01 = _mm_set1_pd(tmax),
                    b23 = b01;
            for (int ax = 0; ax < 3; ++ax) {
                const float* nearp = (r.near[ax] ? nd.hi[ax] : nd.lo[ax]) + g;
                const float* farp = (r.near[ax] ? nd.lo[ax] : nd.hi[ax]) + g;
                __m128 n4 = _mm_load_ps(nearp), f4 = _mm_load_ps(farp);
                __m128d o = _mm_set1_pd(r.o[ax]), inv = _mm_set1_pd(r.inv[ax]);
                __m128d n01 = _mm_cvtps_pd(n4), n23 = _mm_cvtps_pd(_mm_movehl_ps(n4, n4));
                __m128d f01 = _mm_cvtps_pd(f4), f23 = _mm_cvtps_pd(_mm_movehl_ps(f4, f4));
                // maxpd / minpd return their second operand when either is NaN.
                a01 = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(n01, o), inv), a01);
                a23 = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(n23, o), inv), a23);
                b01 = _mm_min_pd(_mm_mul_pd(_mm_mul_pd(_mm_sub_pd(f01, o), inv), widen),
                                 b01);
                b23 = _mm_min_pd(_mm_mul_pd(_mm_mul_pd(_mm_sub_pd(f23, o), inv), widen),
                                 b23);
            }
            _mm_storeu_pd(t0 + g, a01);
            _mm_storeu_pd(t0 + g + 2, a23);
            mask |= (unsigned(_mm_movemask_pd(_mm_cmple_pd(a01, b01))) |
                     unsigned(_mm_movemask_pd(_mm_cmple_pd(a23, b23))) << 2)
                    << g;
        }
        return mask;
    }
};
#endif

#if SNELL_X86_DISPATCH
// The same, four children in one AVX2 register per figure. No FMA: the figures stay
// those of the SSE2 version.
struct IsaAvx2 : Avx2Triangles {
    [[gnu::target("avx2")]] static unsigned boxes(const Bvh::WideNode& nd,
                                                  const BoxRay& r, Real tmin, Real tmax,
                                                  Real t0[Bvh::kWidth]) {
        unsigned mask = 0;
        const __m256d widen = _mm256_set1_pd(kWiden);
        for (int g = 0; g < Bvh::kWidth; g += 4) {
            __m256d a = _mm256_set1_pd(tmin), b = _mm256_set1_pd(tmax);
            for (int ax = 0; ax < 3; ++ax) {
                const float* nearp = (r.near[ax] ? nd.hi[ax] : nd.lo[ax]) + g;
                const float* farp = (r.near[ax] ? nd.lo[ax] : nd.hi[ax]) + g;
                __m256d n = _mm256_cvtps_pd(_mm_load_ps(nearp));
                __m256d f = _mm256_cvtps_pd(_mm_load_ps(farp));
                __m256d o = _mm256_set1_pd(r.o[ax]), inv = _mm256_set1_pd(r.inv[ax]);
                a = _mm256_max_pd(_mm256_mul_pd(_mm256_sub_pd(n, o), inv), a);
                b = _mm256_min_pd(
                    _mm256_mul_pd(_mm256_mul_pd(_mm256_sub_pd(f, o), inv), widen), b);
            }
            _mm256_storeu_pd(t0 + g, a);
            mask |= unsigned(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_LE_OQ))) << g;
        }
        return mask;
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
    const BoxRay boxray(ray.origin, rc.inv_dir, rc.dir_is_neg);
    // The binary tree is below 80 deep (see kMaxSahDepth); each wide level pushes at
    // most kWidth - 1 entries and spans at least one binary level.
    constexpr int kStackSize = (kWidth - 1) * 80 + 1;
    struct Entry {
        Child child;
        Real t;
    };
    Entry stack[kStackSize];
    int sp = 0;
    Child cur = root_;
    for (;;) {
        if (cur.count > 0) {
            for (uint32_t k = cur.index; k < cur.index + cur.count; ++k)
                if (test_batch<kAnyHit, Isa>(shapes_, batches_[k], rc, tmin, &tmax, hit,
                                             found)) {
                    if (kAnyHit) return true;
                    found = true;
                }
        } else {
            const WideNode& nd = nodes_[cur.index];
            alignas(32) Real t0[kWidth];
            // Empty slots (boxes from +inf to -inf) are never entered.
            unsigned mask = Isa::boxes(nd, boxray, tmin, tmax, t0);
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
            if (e.t <= tmax) {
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
