// Reflection and refraction at an interface between dielectrics (15.1-15.14).
#pragma once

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
