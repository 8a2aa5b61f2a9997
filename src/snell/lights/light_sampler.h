// Choosing one light for next-event estimation. `uniform` picks any light alike,
// `power` in proportion to its power, and `bvh` (the default; pbrt-v4's
// BVHLightSampler) walks a tree over the lights' bounds, choosing each child by an
// estimate of its contribution at the shaded point, so that a scene of ten thousand
// small emitters costs a sample of the few that matter. Infinite lights (environments,
// directional lights) are chosen apart, with probability in proportion to their number.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "snell/lights/light.h"
#include "snell/sampling/warp.h"

namespace snell {

struct SampledLight {
    const Light* light;
    double pmf;
};

class LightSampler {
  public:
    virtual ~LightSampler() = default;
    // lights[i]->index must be i.
    virtual std::optional<SampledLight> sample(const LightSampleContext& ctx,
                                               double u) const = 0;
    // The probability that sample() at ctx returns `light`.
    virtual double pmf(const LightSampleContext& ctx, const Light* light) const = 0;
};

std::span<const char* const> light_sampler_names();
std::unique_ptr<LightSampler> make_light_sampler(const std::string& name,
                                                 std::vector<const Light*> lights);

class UniformLightSampler final : public LightSampler {
  public:
    explicit UniformLightSampler(std::vector<const Light*> lights)
        : lights_(std::move(lights)) {}
    std::optional<SampledLight> sample(const LightSampleContext& ctx,
                                       double u) const override;
    double pmf(const LightSampleContext&, const Light*) const override {
        return lights_.empty() ? 0 : 1.0 / lights_.size();
    }

  private:
    std::vector<const Light*> lights_;
};

class PowerLightSampler final : public LightSampler {
  public:
    explicit PowerLightSampler(std::vector<const Light*> lights);
    std::optional<SampledLight> sample(const LightSampleContext& ctx,
                                       double u) const override;
    double pmf(const LightSampleContext&, const Light* light) const override;

  private:
    std::vector<const Light*> lights_;
    Distribution1D dist_;
};

class BvhLightSampler final : public LightSampler {
  public:
    explicit BvhLightSampler(std::vector<const Light*> lights);
    std::optional<SampledLight> sample(const LightSampleContext& ctx,
                                       double u) const override;
    double pmf(const LightSampleContext& ctx, const Light* light) const override;
    size_t node_count() const { return nodes_.size(); }

  private:
    struct Node {
        LightBounds bounds;
        uint32_t child_or_light;  // interior: index of the second child; leaf: light
        bool leaf;
    };
    uint32_t build(std::vector<std::pair<uint32_t, LightBounds>>& items, size_t begin,
                   size_t end, uint64_t trail, int depth);

    std::vector<const Light*> lights_;
    std::vector<const Light*> infinite_;
    std::vector<Node> nodes_;       // root at 0; first child follows its parent
    std::vector<uint64_t> trail_;   // per light index: the path's choices, 1 bit a level
    std::vector<uint8_t> in_tree_;  // per light index
};

}  // namespace snell
