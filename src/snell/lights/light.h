// Light sources of the local model: point, directional, spot and rectangular area lights.
#pragma once

#include <memory>

#include "snell/math/color.h"
#include "snell/math/vector.h"

namespace snell {

// What a point being shaded receives from one light sample.
struct LightSample {
    Vector3 wi;       // unit, from the shaded point toward the light
    double distance;  // to the light; infinite for directional lights
    Color radiance;   // E = color * intensity * attenuation (per sample)
};

class Light {
  public:
    virtual ~Light() = default;
    // Number of samples the Whitted integrator takes (area lights: `samples`).
    virtual int sample_count() const { return 1; }
    // Sample k of sample_count(), jittered by (u1, u2) in [0,1)^2; false if the light
    // sends nothing toward p.
    virtual bool sample(const Point3& p, int k, double u1, double u2,
                        LightSample* s) const = 0;
};

// 1 / (c + l d + q d^2).
struct Attenuation {
    double constant = 1, linear = 0, quadratic = 0;
    double at(double d) const { return 1 / (constant + linear * d + quadratic * d * d); }
};

class PointLight final : public Light {
  public:
    PointLight(const Point3& p, const Color& e, Attenuation a) : p_(p), e_(e), att_(a) {}
    bool sample(const Point3& p, int, double, double, LightSample* s) const override;

  private:
    Point3 p_;
    Color e_;
    Attenuation att_;
};

class DirectionalLight final : public Light {
  public:
    // `direction`: the way the light travels.
    DirectionalLight(const Vector3& direction, const Color& e)
        : to_light_(-normalize(direction)), e_(e) {}
    bool sample(const Point3& p, int, double, double, LightSample* s) const override;

  private:
    Vector3 to_light_;
    Color e_;
};

// A point light restricted to a cone of half-angle `angle` about `direction`, with
// Warn's falloff cos(phi)^falloff inside it.
class SpotLight final : public Light {
  public:
    SpotLight(const Point3& p, const Vector3& direction, double angle_deg, double falloff,
              const Color& e, Attenuation a);
    bool sample(const Point3& p, int, double, double, LightSample* s) const override;

  private:
    Point3 p_;
    Vector3 axis_;
    double cos_angle_, falloff_;
    Color e_;
    Attenuation att_;
};

// Rectangle corner + s u + t v, (s, t) in [0,1]^2. One sample: its centre (hard shadows);
// n samples: stratified jittered points, each carrying E / n (soft shadows).
class AreaLight final : public Light {
  public:
    AreaLight(const Point3& corner, const Vector3& u, const Vector3& v, const Color& e,
              int samples, Attenuation a);
    int sample_count() const override { return samples_; }
    bool sample(const Point3& p, int k, double u1, double u2,
                LightSample* s) const override;

  private:
    Point3 corner_;
    Vector3 u_, v_;
    Color e_;
    int samples_, nx_, ny_;
    Attenuation att_;
};

}  // namespace snell
