// Reflection and refraction at an interface between dielectrics (15.1-15.14).
#pragma once

#include <algorithm>
#include <optional>

#include "snell/math/vector.h"

namespace snell {

// Mirror direction of d about n (15.1): r = d - 2 (d.n) n; n need not face d.
inline Vector3 reflect(const Vector3& d, const Normal3& n) {
    return d - Vector3(n) * (2 * dot(d, n));
}

// Refracted direction (15.11) of the unit direction d through an interface with unit
// normal n facing the incoming side (dot(d, n) < 0), from index n1 into n2; nothing under
// total internal reflection (the radicand of 15.11 below zero, past the critical angle
// of 15.4).
std::optional<Vector3> refract(const Vector3& d, const Normal3& n, double n1, double n2);

// Unpolarized Fresnel reflectance R = (Rs + Rp) / 2 from 15.12-15.14, for the cosine of
// the incidence angle (>= 0); 1 under total internal reflection. T = 1 - R.
double fresnel_dielectric(double cos_i, double n1, double n2);

// The polarized amplitude coefficients of 15.12 (reflection), for tests and tools.
struct FresnelAmplitudes {
    double rs, rp;
};
std::optional<FresnelAmplitudes> fresnel_amplitudes(double cos_i, double n1, double n2);

}  // namespace snell

#include "snell/math/color.h"

namespace snell {

// Unpolarized Fresnel reflectance of a conductor of complex index eta + i k (relative to
// the outside medium), for the cosine of the incidence angle: the exact formula, per
// channel.
double fresnel_complex(double cos_i, double eta, double k);
Color fresnel_complex(double cos_i, const Color& eta, const Color& k);

// Schlick's approximation F0 + (1 - F0) (1 - cos)^5.
inline Color fresnel_schlick(double cos_i, const Color& f0) {
    double m = std::clamp(1 - cos_i, 0.0, 1.0), m5 = m * m * m * m * m;
    return f0 + (Color(1) - f0) * m5;
}

// Reflectance of a dielectric interface of relative index eta (inside over outside) for
// light arriving from outside at cos_i; eta < 1 gives the view from the denser side.
inline double fresnel_dielectric(double cos_i, double eta) {
    return fresnel_dielectric(cos_i, 1.0, eta);
}

// The cosine-weighted hemispherical average of the dielectric reflectance,
// 2 * integral_0^1 F(mu, eta) mu dmu, by quadrature (accurate to 1e-7).
double fresnel_diffuse_reflectance(double eta);

}  // namespace snell
