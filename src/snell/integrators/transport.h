// What the physically based integrators share: spawning rays off surfaces, the stack of
// refracting media a path is inside (so nested and touching dielectrics see the right
// relative index, as the Whitted integrator's media do), next-event estimation with
// multiple importance sampling, and the emission a path finds when it hits a light or
// escapes to the environment.
#pragma once

#include "snell/integrators/integrator.h"
#include "snell/integrators/whitted.h"
#include "snell/shading/bsdf.h"

namespace snell {

class TransportIntegrator : public TileIntegrator {
  public:
    TransportIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                        std::unique_ptr<Filter> filter);

  protected:
    // The state of the medium stack and the BSDF at a surface hit.
    struct Vertex {
        IsectPoint isect;
        Bsdf bsdf;
        bool entering = false;  // the ray came from the side the normal points to
    };
    // Builds the vertex at a hit: the index outside comes from the stack.
    void make_vertex(const Ray& ray, const ShapeHit& hit, const MediumStack& media,
                     Vertex* v) const;
    // The stack after a path crosses the surface of `v` (transmission).
    void cross(const Vertex& v, MediumStack* media) const;
    // A ray leaving the vertex along dir, offset off the surface to the side it goes.
    static Ray spawn(const IsectPoint& isect, const Vector3& dir, double time);

    // One light chosen by the light sampler at ctx and a point sampled on it (two sample
    // dimensions, then two more); nothing when there is none to sample, or when BSDF
    // sampling alone is asked for and the light is not a delta light.
    struct LightChoice {
        const Light* light;
        double p_light;  // the choice's probability times the point's density
        LightLiSample li;
    };
    std::optional<LightChoice> choose_light(const LightSampleContext& ctx,
                                            Sampler& sampler) const;
    // Direct light at the vertex from one light chosen by the light sampler, weighted
    // by MIS against BSDF sampling with the density `bsdf_pdf_lobes` selects; lobes
    // outside `mis_lobes` take the light sample alone (weight 1).
    Color sample_direct(const Vertex& v, const Vector3& wo, double time, Sampler& sampler,
                        RayCounts& counts, SampleLobes mis_lobes) const;
    // Emission found by a BSDF-sampled ray (hit: the surface it reached), MIS-weighted
    // against the light sampler's density from the previous vertex.
    Color emitted_hit(const Ray& ray, const ShapeHit& hit, const IsectPoint& isect,
                      bool count_all, const LightSampleContext& prev,
                      double bsdf_pdf) const;
    Color emitted_escape(const Ray& ray, bool count_all, const LightSampleContext& prev,
                         double bsdf_pdf) const;
    // The first-hit values of the AOVs.
    static void record_aov(const Vertex& v, double t, AovSample* aov);

    const RenderOptions& opt_;
    enum class Strategy { kMis, kLight, kBsdf } strategy_;
};

}  // namespace snell
