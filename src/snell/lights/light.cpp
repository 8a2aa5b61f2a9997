#include "snell/lights/light.h"

#include <cmath>

namespace snell {
namespace {

bool toward(const Point3& from, const Point3& to, const Color& e, const Attenuation& att,
            LightSample* s) {
    Vector3 d = to - from;
    double dist = length(d);
    if (dist == 0) return false;
    s->wi = d / dist;
    s->distance = dist;
    s->radiance = e * att.at(dist);
    return true;
}

}  // namespace

bool PointLight::sample(const Point3& p, int, double, double, LightSample* s) const {
    return toward(p, p_, e_, att_, s);
}

bool DirectionalLight::sample(const Point3&, int, double, double, LightSample* s) const {
    s->wi = to_light_;
    s->distance = std::numeric_limits<double>::infinity();
    s->radiance = e_;
    return true;
}

SpotLight::SpotLight(const Point3& p, const Vector3& direction, double angle_deg,
                     double falloff, const Color& e, Attenuation a)
    : p_(p),
      axis_(normalize(direction)),
      cos_angle_(std::cos(radians(angle_deg))),
      falloff_(falloff),
      e_(e),
      att_(a) {}

bool SpotLight::sample(const Point3& p, int, double, double, LightSample* s) const {
    if (!toward(p, p_, e_, att_, s)) return false;
    double c = -dot(s->wi, axis_);
    if (c < cos_angle_) return false;
    s->radiance *= std::pow(c, falloff_);
    return true;
}

AreaLight::AreaLight(const Point3& corner, const Vector3& u, const Vector3& v,
                     const Color& e, int samples, Attenuation a)
    : corner_(corner), u_(u), v_(v), e_(e), samples_(samples), att_(a) {
    nx_ = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(samples)))));
    ny_ = (samples + nx_ - 1) / nx_;
}

bool AreaLight::sample(const Point3& p, int k, double u1, double u2,
                       LightSample* s) const {
    double a = 0.5, b = 0.5;
    if (samples_ > 1) {
        a = (k % nx_ + u1) / nx_;
        b = (k / nx_ + u2) / ny_;
    }
    if (!toward(p, corner_ + u_ * a + v_ * b, e_, att_, s)) return false;
    s->radiance = s->radiance / samples_;
    return true;
}

}  // namespace snell
