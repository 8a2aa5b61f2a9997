#include "snell/lights/light_sampler.h"

#include <algorithm>
#include <cmath>

namespace snell {
namespace {

constexpr const char* kNames[] = {"bvh", "power", "uniform"};

double clamp_u(double u) { return std::min(u, kOneMinusEpsilon); }

}  // namespace

std::span<const char* const> light_sampler_names() { return kNames; }

std::unique_ptr<LightSampler> make_light_sampler(const std::string& name,
                                                 std::vector<const Light*> lights) {
    if (name == "uniform")
        return std::make_unique<UniformLightSampler>(std::move(lights));
    if (name == "power") return std::make_unique<PowerLightSampler>(std::move(lights));
    if (name == "bvh") return std::make_unique<BvhLightSampler>(std::move(lights));
    return nullptr;
}

std::optional<SampledLight> UniformLightSampler::sample(const LightSampleContext&,
                                                        double u) const {
    if (lights_.empty()) return std::nullopt;
    size_t i = std::min(static_cast<size_t>(u * lights_.size()), lights_.size() - 1);
    return SampledLight{lights_[i], 1.0 / lights_.size()};
}

PowerLightSampler::PowerLightSampler(std::vector<const Light*> lights)
    : lights_(std::move(lights)) {
    std::vector<Real> w;
    for (const Light* l : lights_) w.push_back(std::max(0.0, l->power().average()));
    if (!w.empty()) dist_ = Distribution1D(w);
}

std::optional<SampledLight> PowerLightSampler::sample(const LightSampleContext&,
                                                      double u) const {
    if (lights_.empty()) return std::nullopt;
    Real pmf;
    size_t i = dist_.sample_discrete(u, &pmf);
    return SampledLight{lights_[i], pmf};
}

double PowerLightSampler::pmf(const LightSampleContext&, const Light* light) const {
    if (lights_.empty()) return 0;
    return dist_.pmf(light->index);
}

BvhLightSampler::BvhLightSampler(std::vector<const Light*> lights)
    : lights_(std::move(lights)), trail_(lights_.size(), 0), in_tree_(lights_.size(), 0) {
    std::vector<std::pair<uint32_t, LightBounds>> items;
    for (const Light* l : lights_) {
        auto b = l->bounds();
        if (!b) {
            infinite_.push_back(l);
        } else if (b->phi > 0) {
            items.emplace_back(l->index, *b);
        }
    }
    if (!items.empty()) build(items, 0, items.size(), 0, 0);
}

uint32_t BvhLightSampler::build(std::vector<std::pair<uint32_t, LightBounds>>& items,
                                size_t begin, size_t end, uint64_t trail, int depth) {
    uint32_t me = static_cast<uint32_t>(nodes_.size());
    if (end - begin == 1 || depth >= 63) {
        // A leaf (past 63 levels the trail has no bits left: the rest share one leaf by
        // uniting their bounds; this needs 2^63 lights).
        LightBounds b = items[begin].second;
        for (size_t i = begin + 1; i < end; ++i) b = unite(b, items[i].second);
        b.prepare();
        nodes_.push_back({b, items[begin].first, true});
        trail_[items[begin].first] = trail;
        in_tree_[items[begin].first] = 1;
        return me;
    }
    // Split by pbrt-v4's cost: power times the solid angle the normals' cones reach
    // (M_omega) times the surface area of the bounds, over 12 buckets per axis.
    Bounds3 box, centroids;
    for (size_t i = begin; i < end; ++i) {
        box.extend(items[i].second.bounds);
        centroids.extend(items[i].second.bounds.centroid());
    }
    auto cost = [&](const LightBounds& b, int dim) {
        double to = std::acos(std::clamp(b.cos_theta_o, -1.0, 1.0));
        double te = std::acos(std::clamp(b.cos_theta_e, -1.0, 1.0));
        double tw = std::min(to + te, kPi);
        double so = safe_sqrt(1 - b.cos_theta_o * b.cos_theta_o);
        double m_omega =
            2 * kPi * (1 - b.cos_theta_o) +
            kPi / 2 * (2 * tw * so - std::cos(to - 2 * tw) - 2 * to * so + b.cos_theta_o);
        Vector3 d = box.diagonal();
        double kr = d[dim] > 0 ? max_abs_component(d) / d[dim] : 1;
        double area = b.bounds.surface_area();
        return b.phi * m_omega * kr * (area > 0 ? area : 1e-30);
    };
    constexpr int kBuckets = 12;
    double best = kInfinity;
    int best_dim = -1, best_bucket = -1;
    for (int dim = 0; dim < 3; ++dim) {
        double lo = centroids.lo[dim], hi = centroids.hi[dim];
        if (!(hi > lo)) continue;
        LightBounds buckets[kBuckets];
        for (size_t i = begin; i < end; ++i) {
            double c = items[i].second.bounds.centroid()[dim];
            int k =
                std::min(kBuckets - 1, static_cast<int>(kBuckets * (c - lo) / (hi - lo)));
            buckets[k] = unite(buckets[k], items[i].second);
        }
        for (int split = 0; split < kBuckets - 1; ++split) {
            LightBounds a, b;
            for (int k = 0; k <= split; ++k) a = unite(a, buckets[k]);
            for (int k = split + 1; k < kBuckets; ++k) b = unite(b, buckets[k]);
            if (a.phi == 0 || b.phi == 0) continue;
            double c = cost(a, dim) + cost(b, dim);
            if (c < best) best = c, best_dim = dim, best_bucket = split;
        }
    }
    size_t mid;
    if (best_dim < 0 || depth > 40) {
        // Every centroid alike, or a deep, lopsided tree: split at the median of the
        // widest axis, so that no path outgrows the 64-bit trail.
        mid = (begin + end) / 2;
        int axis = centroids.max_extent();
        std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                         [axis](const auto& a, const auto& b) {
                             return a.second.bounds.centroid()[axis] <
                                    b.second.bounds.centroid()[axis];
                         });
    } else {
        double lo = centroids.lo[best_dim], hi = centroids.hi[best_dim];
        auto it = std::partition(
            items.begin() + begin, items.begin() + end, [&](const auto& item) {
                double c = item.second.bounds.centroid()[best_dim];
                int k = std::min(kBuckets - 1,
                                 static_cast<int>(kBuckets * (c - lo) / (hi - lo)));
                return k <= best_bucket;
            });
        mid = it - items.begin();
        if (mid == begin || mid == end) mid = (begin + end) / 2;
    }
    nodes_.push_back({LightBounds(), 0, false});
    build(items, begin, mid, trail, depth + 1);
    uint32_t second = build(items, mid, end, trail | (uint64_t(1) << depth), depth + 1);
    nodes_[me].child_or_light = second;
    nodes_[me].bounds = unite(nodes_[me + 1].bounds, nodes_[second].bounds);
    nodes_[me].bounds.prepare();
    return me;
}

std::optional<SampledLight> BvhLightSampler::sample(const LightSampleContext& ctx,
                                                    double u) const {
    // Infinite lights first, in proportion to their number (the tree counts as one).
    size_t ninf = infinite_.size();
    double p_inf = double(ninf) / (ninf + (nodes_.empty() ? 0 : 1));
    if (u < p_inf) {
        u /= p_inf;
        size_t i = std::min(static_cast<size_t>(u * ninf), ninf - 1);
        return SampledLight{infinite_[i], p_inf / ninf};
    }
    if (nodes_.empty()) return std::nullopt;
    u = clamp_u((u - p_inf) / (1 - p_inf));
    double pmf = 1 - p_inf;
    uint32_t n = 0;
    // A child is chosen only with non-zero importance; a root that is a leaf is checked.
    if (nodes_[0].leaf && nodes_[0].bounds.importance(ctx.p, ctx.n) <= 0)
        return std::nullopt;
    while (!nodes_[n].leaf) {
        const Node &a = nodes_[n + 1], &b = nodes_[nodes_[n].child_or_light];
        double ia = a.bounds.importance(ctx.p, ctx.n),
               ib = b.bounds.importance(ctx.p, ctx.n);
        if (ia == 0 && ib == 0) return std::nullopt;
        double pa = ia / (ia + ib);
        if (u < pa) {
            n = n + 1;
            pmf *= pa;
            u = clamp_u(u / pa);
        } else {
            n = nodes_[n].child_or_light;
            pmf *= 1 - pa;
            u = clamp_u((u - pa) / (1 - pa));
        }
    }
    return SampledLight{lights_[nodes_[n].child_or_light], pmf};
}

double BvhLightSampler::pmf(const LightSampleContext& ctx, const Light* light) const {
    size_t ninf = infinite_.size();
    double p_inf = double(ninf) / (ninf + (nodes_.empty() ? 0 : 1));
    if (!in_tree_[light->index]) {
        auto b = light->bounds();
        return b ? 0 : p_inf / ninf;  // infinite, or a light of no power
    }
    uint64_t trail = trail_[light->index];
    double pmf = 1 - p_inf;
    uint32_t n = 0;
    for (int depth = 0; !nodes_[n].leaf; ++depth) {
        const Node &a = nodes_[n + 1], &b = nodes_[nodes_[n].child_or_light];
        double ia = a.bounds.importance(ctx.p, ctx.n),
               ib = b.bounds.importance(ctx.p, ctx.n);
        if (ia == 0 && ib == 0) return 0;
        if (trail & (uint64_t(1) << depth)) {
            pmf *= ib / (ia + ib);
            n = nodes_[n].child_or_light;
        } else {
            pmf *= ia / (ia + ib);
            n = n + 1;
        }
    }
    return nodes_[n].child_or_light == light->index ? pmf : 0;
}

}  // namespace snell
