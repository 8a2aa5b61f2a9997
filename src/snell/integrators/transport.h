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

// The adjoint BSDF's factor for shading normals where importance travels (Veach 1997,
// 5.3.2; pbrt-v3's CorrectShadingNormal): for paths traced from the lights, with ns the
// shading and ng the geometric normal.
double importance_shading_factor(const Vector3& wo, const Vector3& wi, const Vector3& ns,
                                 const Normal3& ng);

class TransportIntegrator : public TileIntegrator {
  public:
    TransportIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                        std::unique_ptr<Filter> filter);

  protected:
    // The state of the medium stack and the BSDF at a surface hit.
    struct Vertex {
        IsectPoint isect;
        Bsdf bsdf;
        MaterialContext ctx;    // what the BSDF was built with (the index outside)
        bool entering = false;  // the ray came from the side the normal points to
    };
    // Builds the vertex at a hit: the index outside comes from the stack; in a spectral
    // render the BSDF is at the wavelengths `lambda` (which a dispersive material may
    // reduce to the hero); `regularize` widens its near-specular lobes.
    void make_vertex(const Ray& ray, const ShapeHit& hit, const MediumStack& media,
                     Vertex* v, SampledWavelengths* lambda = nullptr,
                     bool regularize = false) const;
    // The stack after a path crosses the surface of `v` (transmission).
    void cross(const Vertex& v, MediumStack* media) const;
    // A ray leaving the vertex along dir, offset off the surface to the side it goes.
    static Ray spawn(const IsectPoint& isect, const Vector3& dir, double time);
    // The ray that continues a path from v along wi (wo: the way it arrived): spawned
    // off the surface, the stack crossing v's surface when wi goes through it, the
    // segment counted as reflected or transmitted; *through says which, when asked.
    Ray continue_path(const Vertex& v, const Vector3& wo, const Vector3& wi, double time,
                      MediumStack* media, RayCounts& counts,
                      bool* through = nullptr) const;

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
    // outside `mis_lobes` take the light sample alone (weight 1). Unweighted (the light
    // sample alone for every lobe) where no BSDF-sampled continuation will count the
    // emitters it reaches (sppm's visible points).
    Color sample_direct(const Vertex& v, const Vector3& wo, double time, Sampler& sampler,
                        RayCounts& counts, SampleLobes mis_lobes,
                        bool weighted = true) const;
    // Emission found by a BSDF-sampled ray (hit: the surface it reached), MIS-weighted
    // against the light sampler's density from the previous vertex.
    // In a spectral render (lambda not null) both are at the wavelengths.
    Color emitted_hit(const Ray& ray, const ShapeHit& hit, const IsectPoint& isect,
                      bool count_all, const LightSampleContext& prev, double bsdf_pdf,
                      const SampledWavelengths* lambda = nullptr) const;
    Color emitted_escape(const Ray& ray, bool count_all, const LightSampleContext& prev,
                         double bsdf_pdf,
                         const SampledWavelengths* lambda = nullptr) const;
    // The first-hit values of the AOVs.
    static void record_aov(const Vertex& v, double t, AovSample* aov);

    const RenderOptions& opt_;
    enum class Strategy { kMis, kLight, kBsdf } strategy_;
};

}  // namespace snell
