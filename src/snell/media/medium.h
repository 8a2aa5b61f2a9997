// Participating media (the chapter's "scattering", slide 70): a homogeneous medium of
// absorption sigma_a, scattering sigma_s and emission Le per unit length, with the
// Henyey-Greenstein phase function. Media fill closed objects (`interior`) and the space
// around the camera (`camera.medium`); the `volpath` integrator samples them.
#pragma once

#include <string>

#include "snell/math/color.h"
#include "snell/math/ray.h"
#include "snell/math/vector.h"

namespace snell {

// Henyey and Greenstein (1941): p(wo, wi) = (1 - g^2) / (4 pi (1 + g^2 + 2 g cos)^1.5)
// with cos = dot(wo, wi), wo pointing back along the incoming ray (pbrt's convention):
// g > 0 scatters forward (wi near -wo). Normalized over the sphere.
struct HenyeyGreenstein {
    double g = 0;
    double p(const Vector3& wo, const Vector3& wi) const;
    // A direction distributed exactly as p (so f / pdf = 1); *pdf = p(wo, wi).
    Vector3 sample(const Vector3& wo, const Point2& u, double* pdf) const;
};

// Homogeneous: the coefficients are the same everywhere inside (heterogeneous grids are
// a later step).
class Medium {
  public:
    Medium(std::string name, const Color& sigma_a, const Color& sigma_s, double g,
           const Color& Le);
    const std::string& name() const { return name_; }
    const Color& sigma_a() const { return sigma_a_; }
    const Color& sigma_s() const { return sigma_s_; }
    const Color& sigma_t() const { return sigma_t_; }
    const HenyeyGreenstein& phase() const { return phase_; }
    bool emissive() const { return !Le_.is_black(); }

    // Beer-Lambert transmittance over distance d: exp(-sigma_t d) per channel.
    Color transmittance(double d) const;
    // The emission a ray gathers over [0, d]: the integral of Tr(s) sigma_a Le ds,
    // sigma_a Le (1 - exp(-sigma_t d)) / sigma_t per channel (sigma_a Le d where
    // sigma_t = 0).
    Color emission(double d) const;

    // Distance sampling with spectral MIS over the channels (pbrt-v3's
    // HomogeneousMedium::Sample): a channel chosen by u_channel, a free-flight distance
    // by exp(-sigma_t[c] t); the density is the mean over the channels. A distance below
    // tmax is a scattering event (weight Tr sigma_s / pdf); otherwise the ray reaches
    // tmax (weight Tr / P(t >= tmax)). A medium that only absorbs never scatters: the
    // weight is then its transmittance to tmax.
    struct Sample {
        bool scattered = false;
        double t = 0;
        Color weight{1};
    };
    Sample sample(double tmax, double u_channel, double u_distance) const;

  private:
    std::string name_;
    Color sigma_a_, sigma_s_, sigma_t_, Le_;
    HenyeyGreenstein phase_;
};

}  // namespace snell
