// Volumetric path tracing: the path tracer of path.h, with participating media along
// the way (pbrt-v3's VolPathIntegrator for homogeneous media; pbrt-v4's and Mitsuba 3's
// volpath do the same with null scattering for heterogeneous ones). Each segment in a
// medium samples a free-flight distance (spectral MIS over the channels); a scattering
// event gathers direct light through the phase function and continues in a direction
// the phase function samples, with MIS between the two as at surfaces. Shadow rays
// carry the transmittance of every medium they cross and pass through medium
// boundaries without a surface (`interface`); emissive media add their emission
// integrated along each segment. Depth counts surface bounces and scattering events.
#pragma once

#include "snell/integrators/transport.h"

namespace snell {

class VolPathIntegrator final : public TransportIntegrator {
  public:
    VolPathIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                      std::unique_ptr<Filter> filter);
    Color li(const Ray& ray, Sampler& sampler, ThreadStats& stats, AovSample* aov,
             SampledWavelengths* lambda) const override;

  private:
    // The stack after a path crosses the surface of `v`: a dielectric's index and
    // medium, or an interface's medium at the index around it.
    void cross_media(const Vertex& v, MediumStack* media) const;
    // Transmittance from shadow's origin toward `target` (a point, or infinitely far
    // along the ray when `infinite`) through the media on the way: 0 where an opaque
    // surface blocks it, interfaces crossed (ratio tracking in grids takes its random
    // numbers from sampler).
    Color transmittance(Ray shadow, const Point3& target, bool infinite, double tmax,
                        MediumStack media, Sampler& sampler, RayCounts& counts,
                        const SampledWavelengths* lambda) const;
    // Light from one sampled light at `ctx`: f(wi, &pdf) is the BSDF times the cosine
    // (or the phase function) and its sampling density; `origin(wi)` the shadow ray's
    // start; `media_toward(wi)` the media it starts in. At lambda's wavelengths in a
    // spectral render.
    template <class F, class O, class M>
    Color direct(const LightSampleContext& ctx, double time, Sampler& sampler,
                 RayCounts& counts, F&& f, O&& origin, M&& media_toward,
                 const SampledWavelengths* lambda) const;
};

}  // namespace snell
