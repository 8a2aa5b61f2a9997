// Bidirectional path tracing (Veach and Guibas 1995, Veach 1997 ch. 10) as pbrt-v3's
// BDPTIntegrator does it: per pixel sample a camera subpath and a light subpath, every
// connection (s light vertices, t camera vertices) evaluated and weighted by the
// balance heuristic over all the strategies that could have made the same path.
// Strategies with t = 1 (light tracing: a light subpath vertex seen by the camera)
// land on whatever pixel they reach, as splats in the film. It finds what unidirectional
// path tracing cannot: caustics from small lights seen through specular surfaces.
//
// Depth as for `path`: max_depth bounces after the camera hit, so the longest path has
// max_depth + 2 segments. No Russian roulette, no clamping unless render.clamp asks.
#pragma once

#include <memory>

#include "snell/integrators/transport.h"
#include "snell/lights/light_sampler.h"

namespace snell {

class BdptIntegrator final : public TransportIntegrator {
  public:
    BdptIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                   std::unique_ptr<Filter> filter);
    void render(uint64_t first, uint64_t end, Film* film, std::atomic<uint64_t>* done,
                std::vector<ThreadStats>* stats) override;
    Color li(const Ray& ray, Sampler& sampler, ThreadStats& stats, AovSample* aov,
             SampledWavelengths* lambda) const override;

    // Renders strategy (s, t) alone, without MIS weights (each strategy is an unbiased
    // estimate of the paths it can make: the tests compare them).
    void only_strategy(int s, int t) { only_s_ = s, only_t_ = t; }

    struct PathVertex;

  private:
    // In a spectral render both subpaths and their connections are at the sample's
    // wavelengths `lambda` (null: RGB); a dispersive glass on either subpath leaves the
    // hero alone for the whole sample, as in pbrt-v4.
    int camera_subpath(const Ray& ray, Sampler& sampler, RayCounts& counts,
                       PathVertex* path, AovSample* aov,
                       SampledWavelengths* lambda) const;
    int light_subpath(double time, Sampler& sampler, RayCounts& counts, PathVertex* path,
                      SampledWavelengths* lambda) const;
    int random_walk(Ray ray, Sampler& sampler, RayCounts& counts, Color beta, double pdf,
                    int max_vertices, TransportMode mode, PathVertex* path,
                    SampledWavelengths* lambda) const;
    // The contribution of strategy (s, t), MIS-weighted; for t = 1, *x, *y receive the
    // image position it lands on.
    Color connect(PathVertex* light, PathVertex* camera, int s, int t, Sampler& sampler,
                  RayCounts& counts, double* x, double* y,
                  const SampledWavelengths* lambda) const;
    double mis_weight(PathVertex* light, PathVertex* camera, PathVertex& sampled, int s,
                      int t) const;
    bool visible(const PathVertex& a, const PathVertex& b, RayCounts& counts) const;
    // Whether a path from the light at infinity `end` can reach `next` (inside the
    // cylinder its starting disk sweeps).
    bool inside_light_cylinder(const PathVertex& end, const PathVertex& next) const;
    // pbrt-v3's Vertex helpers that need the scene.
    double pdf(const PathVertex& v, const PathVertex* prev, const PathVertex& next) const;
    double pdf_light(const PathVertex& v, const PathVertex& next) const;
    double pdf_light_origin(const PathVertex& v, const PathVertex& next) const;
    double infinite_light_density(const Vector3& toward_light) const;
    Color emitted(const PathVertex& v, const PathVertex& toward,
                  const SampledWavelengths* lambda) const;

    std::unique_ptr<LightSampler> lights_;  // by power: the same choice everywhere
    int max_depth_;                         // pbrt's: interior vertices of a path
    Film* film_ = nullptr;                  // for the splats of render()'s film
    int only_s_ = -1, only_t_ = -1;
};

}  // namespace snell
