// Unidirectional path tracing (Kajiya 1986) as pbrt-v4's PathIntegrator and Mitsuba 3's
// `path` do it: at every vertex, light from one light chosen by the light sampler (next-
// event estimation), the path continued by sampling the BSDF, and emitters hit by that
// continuation counted with multiple importance sampling (Veach's power heuristic);
// Russian roulette from render.rr_depth on, no clamping unless render.clamp asks.
// Depth: the camera hit is vertex 0; max_depth further bounces follow, each gathering
// direct light, and the emission of the vertex after the last still counts.
#pragma once

#include "snell/integrators/transport.h"

namespace snell {

class PathIntegrator final : public TransportIntegrator {
  public:
    using TransportIntegrator::TransportIntegrator;
    Color li(const Ray& ray, Sampler& sampler, ThreadStats& stats, AovSample* aov,
             SampledWavelengths* lambda) const override;
};

}  // namespace snell
