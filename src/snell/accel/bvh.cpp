#include "snell/accel/bvh.h"

#include <algorithm>
#include <array>

namespace snell {
namespace {

constexpr int kBins = 16;
constexpr uint32_t kMaxLeaf = 8;
constexpr Real kTraversalCost = 0.125;  // relative to one primitive test

}  // namespace

Bvh::Bvh(const std::vector<const Shape*>& shapes) : shapes_(shapes) {
    std::vector<Bounds3> bounds;
    collect_primitives(shapes_, &refs_, &bounds, &unbounded_);
    if (refs_.empty()) return;
    std::vector<Point3> centroids(bounds.size());
    for (size_t i = 0; i < bounds.size(); ++i) centroids[i] = bounds[i].centroid();
    nodes_.reserve(2 * refs_.size() / 2 + 1);
    build(bounds, centroids, 0, static_cast<uint32_t>(refs_.size()), 0);
}

size_t Bvh::memory_bytes() const {
    return nodes_.size() * sizeof(Node) +
           (refs_.size() + unbounded_.size()) * sizeof(PrimRef);
}

uint32_t Bvh::build(std::vector<Bounds3>& bounds, std::vector<Point3>& centroids,
                    uint32_t begin, uint32_t end, int depth) {
    uint32_t index = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back({});
    Bounds3 box, cbox;
    for (uint32_t i = begin; i < end; ++i) {
        box.extend(bounds[i]);
        cbox.extend(centroids[i]);
    }
    uint32_t n = end - begin;
    auto make_leaf = [&] {
        nodes_[index].bounds = box;
        nodes_[index].offset = begin;
        nodes_[index].count = static_cast<uint16_t>(n);
        return index;
    };
    if (n <= 2 || depth >= 60) {
        if (n <= 0xFFFF) return make_leaf();
    }
    int axis = cbox.max_extent();
    Real extent = cbox.hi[axis] - cbox.lo[axis];
    uint32_t mid = begin + n / 2;
    if (extent > 0) {
        // Binned SAH: cost of every split between bins.
        struct Bin {
            Bounds3 b;
            uint32_t count = 0;
        };
        std::array<Bin, kBins> bins;
        auto bin_of = [&](const Point3& c) {
            int b = static_cast<int>(kBins * ((c[axis] - cbox.lo[axis]) / extent));
            return std::clamp(b, 0, kBins - 1);
        };
        for (uint32_t i = begin; i < end; ++i) {
            Bin& bin = bins[bin_of(centroids[i])];
            bin.b.extend(bounds[i]);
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
        if (n <= kMaxLeaf && split_cost >= n) return make_leaf();
        // Partition refs, bounds and centroids together.
        uint32_t i = begin, j = end;
        while (i < j) {
            if (bin_of(centroids[i]) <= best) {
                ++i;
            } else {
                --j;
                std::swap(refs_[i], refs_[j]);
                std::swap(bounds[i], bounds[j]);
                std::swap(centroids[i], centroids[j]);
            }
        }
        mid = i;
    }
    if (mid == begin || mid == end) {
        if (n <= kMaxLeaf) return make_leaf();
        // All centroids in one bin (or coincident): split the list in half.
        mid = begin + n / 2;
    }
    build(bounds, centroids, begin, mid, depth + 1);
    uint32_t second = build(bounds, centroids, mid, end, depth + 1);
    Node& node = nodes_[index];
    node.bounds = box;
    node.offset = second;
    node.count = 0;
    node.axis = static_cast<uint16_t>(axis);
    return index;
}

template <bool kAnyHit>
bool Bvh::traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    bool found = false;
    for (const PrimRef& r : unbounded_) {
        ShapeHit h;
        if (test_primitive(shapes_, r, ray, tmin, tmax, &h)) {
            if (kAnyHit) return true;
            *hit = h;
            tmax = h.t;
            found = true;
        }
    }
    if (nodes_.empty()) return found;
    Vector3 inv(1 / ray.direction.x, 1 / ray.direction.y, 1 / ray.direction.z);
    int neg[3] = {inv.x < 0, inv.y < 0, inv.z < 0};
    uint32_t stack[128];
    int sp = 0;
    uint32_t node = 0;
    for (;;) {
        const Node& nd = nodes_[node];
        Real t_enter;
        if (intersect_bounds(nd.bounds, ray.origin, inv, neg, tmin, tmax, &t_enter)) {
            if (nd.count > 0) {
                for (uint32_t i = nd.offset; i < nd.offset + nd.count; ++i) {
                    ShapeHit h;
                    if (test_primitive(shapes_, refs_[i], ray, tmin, tmax, &h)) {
                        if (kAnyHit) return true;
                        *hit = h;
                        tmax = h.t;
                        found = true;
                    }
                }
            } else {
                // Nearer child first.
                if (neg[nd.axis]) {
                    stack[sp++] = node + 1;
                    node = nd.offset;
                } else {
                    stack[sp++] = nd.offset;
                    node = node + 1;
                }
                continue;
            }
        }
        if (sp == 0) break;
        node = stack[--sp];
    }
    return found;
}

bool Bvh::intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    return traverse<false>(ray, tmin, tmax, hit);
}

bool Bvh::occluded(const Ray& ray, Real tmin, Real tmax) const {
    ShapeHit h;
    return traverse<true>(ray, tmin, tmax, &h);
}

}  // namespace snell
