#include "snell/accel/bvh.h"

#include <tbb/task_group.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace snell {
namespace {

constexpr int kBins = 32;
constexpr uint32_t kMaxLeaf = 8;
constexpr Real kTraversalCost =
    1.0;  // relative to one primitive test     // relative to one primitive test     //
          // relative to one primitive test      // relative to one primitive test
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

// The builder: works on ranges of an index array, so that subtrees are independent.
// A subtree of n primitives rooted at interior node `base` owns the node indices
// [base, base + n - 1): its left subtree starts at base + 1, its right one at base + nl.
// The layout is thus fixed by the input alone; unused indices are compacted afterwards.
struct Builder {
    const std::vector<Bounds3>& bounds;
    std::vector<Point3> centroids;
    std::vector<uint32_t> order;
    std::vector<Bvh::Node> nodes;
    std::vector<uint8_t> used;

    explicit Builder(const std::vector<Bounds3>& b) : bounds(b) {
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
        Bounds3 box, cbox;
        for (uint32_t i = begin; i < end; ++i) {
            box.extend(bounds[order[i]]);
            cbox.extend(centroids[order[i]]);
        }
        *box_out = box;
        uint32_t mid = split(begin, end, box, cbox, depth);
        if (mid == begin) return {begin, n};  // a leaf
        Bvh::Node& node = nodes[base];
        used[base] = 1;
        Bounds3 lb, rb;
        Bvh::Child l, r;
        uint32_t nl = mid - begin;
        if (n >= kParallelGrain) {
            tbb::task_group g;
            g.run([&] { l = build(begin, mid, base + 1, depth + 1, &lb); });
            r = build(mid, end, base + nl, depth + 1, &rb);
            g.wait();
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
                   int depth) {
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
            uint32_t count = 0;
        };
        std::array<Bin, kBins> bins;
        Real scale = kBins / extent;
        auto bin_of = [&](uint32_t i) {
            int b = static_cast<int>((centroids[i][axis] - lo) * scale);
            return std::clamp(b, 0, kBins - 1);
        };
        for (uint32_t i = begin; i < end; ++i) {
            Bin& bin = bins[bin_of(order[i])];
            bin.b.extend(bounds[order[i]]);
            ++bin.count;
        }
        std::array<Real, kBins - 1> cost;
        Bounds3 acc;
        uint32_t cnt = 0;
        for (int i = 0; i < kBins - 1; ++i) {
            acc.extend(bins[i].b);
            cnt += bins[i].count;
            cost[i] = cnt * acc.surface_area();
        }
        acc = Bounds3();
        cnt = 0;
        for (int i = kBins - 1; i > 0; --i) {
            acc.extend(bins[i].b);
            cnt += bins[i].count;
            cost[i - 1] += cnt * acc.surface_area();
        }
        int best =
            static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
        Real area = box.surface_area();
        Real split_cost = kTraversalCost + (area > 0 ? cost[best] / area : n);
        if (n <= kMaxLeaf && split_cost >= n) return begin;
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

// Slab tests of a node's four children, in double from the float boxes: entry and exit
// distances clipped to [tmin, tmax]; a child is entered when t0 <= t1. The exit is
// widened by a few ulps so that rounding never rejects a box the ray touches, and a NaN
// (an axis-parallel ray on a slab plane) keeps the running bound.
[[gnu::always_inline]] inline void slab_test_4(const Bvh::Node4& nd, const BoxRay& r,
                                               Real tmin, Real tmax, Real t0[4],
                                               Real t1[4]) {
    constexpr Real kWiden = 1 + 4 * std::numeric_limits<Real>::epsilon();
#ifdef __SSE2__
    __m128d a01 = _mm_set1_pd(tmin), a23 = a01, b01 = _mm_set1_pd(tmax), b23 = b01;
    const __m128d widen = _mm_set1_pd(kWiden);
    for (int ax = 0; ax < 3; ++ax) {
        const float* nearp = r.near[ax] ? nd.hi[ax] : nd.lo[ax];
        const float* farp = r.near[ax] ? nd.lo[ax] : nd.hi[ax];
        __m128 n4 = _mm_load_ps(nearp), f4 = _mm_load_ps(farp);
        __m128d o = _mm_set1_pd(r.o[ax]), inv = _mm_set1_pd(r.inv[ax]);
        __m128d n01 = _mm_cvtps_pd(n4), n23 = _mm_cvtps_pd(_mm_movehl_ps(n4, n4));
        __m128d f01 = _mm_cvtps_pd(f4), f23 = _mm_cvtps_pd(_mm_movehl_ps(f4, f4));
        // maxpd / minpd return their second operand when either is NaN.
        a01 = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(n01, o), inv), a01);
        a23 = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(n23, o), inv), a23);
        b01 = _mm_min_pd(_mm_mul_pd(_mm_mul_pd(_mm_sub_pd(f01, o), inv), widen), b01);
        b23 = _mm_min_pd(_mm_mul_pd(_mm_mul_pd(_mm_sub_pd(f23, o), inv), widen), b23);
    }
    _mm_storeu_pd(t0, a01);
    _mm_storeu_pd(t0 + 2, a23);
    _mm_storeu_pd(t1, b01);
    _mm_storeu_pd(t1 + 2, b23);
#else
    for (int c = 0; c < 4; ++c) {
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
        t1[c] = b;
    }
#endif
}

}  // namespace

Bvh::Bvh(const std::vector<const Shape*>& shapes) : shapes_(shapes) {
    PrimitiveSet set(shapes);
    unbounded_ = std::move(set.unbounded);
    if (set.bounded.empty()) return;
    Builder b(set.bounds);
    root_ = b.build(0, static_cast<uint32_t>(set.bounded.size()), 0, 0, &root_bounds_);
    // Primitives in leaf order.
    prims_.resize(set.bounded.size());
    for (size_t i = 0; i < prims_.size(); ++i) prims_[i] = set.bounded[b.order[i]];
    // Collapse the binary tree into the 4-wide one, depth first from the root.
    if (root_.count == 0) root_ = {collapse(b.nodes, root_), 0};
}

// Gathers up to four children for the node standing for binary child c: starting from c's
// two children, repeatedly opens the interior one with the largest surface area.
uint32_t Bvh::collapse(const std::vector<Node>& bin, const Child& c) {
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
    Slot slots[4];
    int count = 2;
    slots_of(c.index, slots);
    while (count < 4) {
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
    for (int k = 0; k < 4; ++k) {
        Node4& n = nodes_[index];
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
        if (ch.count == 0) ch.index = collapse(bin, ch);  // may reallocate nodes_
        nodes_[index].child[k] = ch;
    }
    return index;
}

size_t Bvh::memory_bytes() const {
    return nodes_.size() * sizeof(Node) +
           (prims_.size() + unbounded_.size()) * sizeof(FlatPrim);
}

template <bool kAnyHit>
bool Bvh::traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    RayContext rc(ray);
    bool found = test_primitives<kAnyHit>(shapes_, unbounded_.data(), unbounded_.size(),
                                          rc, tmin, &tmax, hit);
    if (kAnyHit && found) return true;
    if (prims_.empty()) return found;
    Real t_enter;
    if (!intersect_bounds(root_bounds_, ray.origin, rc.inv_dir, rc.dir_is_neg, tmin, tmax,
                          &t_enter))
        return found;
    const BoxRay boxray(ray.origin, rc.inv_dir, rc.dir_is_neg);
    // The binary tree is below 80 deep (see kMaxSahDepth); each 4-wide level pushes at
    // most three entries and spans at least one binary level.
    constexpr int kStackSize = 3 * 80 + 1;
    struct Entry {
        Child child;
        Real t;
    };
    Entry stack[kStackSize];
    int sp = 0;
    Child cur = root_;
    for (;;) {
        if (cur.count > 0) {
            if (test_primitives<kAnyHit>(shapes_, prims_.data() + cur.index, cur.count,
                                         rc, tmin, &tmax, hit)) {
                if (kAnyHit) return true;
                found = true;
            }
        } else {
            const Node4& nd = nodes_[cur.index];
            Real t0[4], t1[4];
            slab_test_4(nd, boxray, tmin, tmax, t0, t1);
            // The children entered, nearest first (an insertion sort of at most four).
            Entry hit4[4];
            int nh = 0;
            for (int k = 0; k < 4; ++k) {
                if (!(t0[k] <= t1[k]) || nd.child[k].count == kEmptySlot) continue;
                Entry e{nd.child[k], t0[k]};
                int j = nh++;
                while (j > 0 && hit4[j - 1].t > e.t) hit4[j] = hit4[j - 1], --j;
                hit4[j] = e;
            }
            if (nh > 0) {
                for (int k = nh - 1; k >= 1; --k) stack[sp++] = hit4[k];
                cur = hit4[0].child;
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

bool Bvh::intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    return traverse<false>(ray, tmin, tmax, hit);
}

bool Bvh::occluded(const Ray& ray, Real tmin, Real tmax) const {
    ShapeHit h;
    return traverse<true>(ray, tmin, tmax, &h);
}

}  // namespace snell
