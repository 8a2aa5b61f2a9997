// Distributed ray tracing (Cook, Porter and Carpenter 1984): the chapter's recursion,
// with each ray sampling what Whitted's can only point at. At every hit, direct light
// from a light chosen at random (area lights sampled over their surface: soft shadows),
// and one continuation ray drawn from the glossy and specular lobes (blurred
// reflection and refraction); the camera samples the lens (depth of field), the shutter
// (motion blur) and the pixel (antialiasing). Diffuse interreflection is left to the
// ambient term, as in the paper: render.ambient times the surface's ambient reflectance.
// Emitters reached by continuation rays are weighted by MIS against the light samples.
#pragma once

#include "snell/integrators/transport.h"

namespace snell {

class DistributedIntegrator final : public TransportIntegrator {
  public:
    using TransportIntegrator::TransportIntegrator;
    Color li(const Ray& ray, Sampler& sampler, ThreadStats& stats, AovSample* aov,
             SampledWavelengths* lambda) const override;
};

}  // namespace snell
