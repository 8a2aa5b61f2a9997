#include "snell/shading/fresnel.h"

#include <algorithm>
#include <cmath>

namespace snell {

std::optional<Vector3> refract(const Vector3& d, const Normal3& n, double n1, double n2) {
    double eta = n1 / n2;
    double cos_i = -dot(d, n);
    double k = 1 - eta * eta * (1 - cos_i * cos_i);
    if (k < 0) return std::nullopt;
    return normalize(d * eta + Vector3(n) * (eta * cos_i - std::sqrt(k)));
}

std::optional<FresnelAmplitudes> fresnel_amplitudes(double cos_i, double n1, double n2) {
    cos_i = std::clamp(cos_i, 0.0, 1.0);
    double sin_i2 = 1 - cos_i * cos_i;
    double sin_t2 = (n1 / n2) * (n1 / n2) * sin_i2;
    if (sin_t2 >= 1) return std::nullopt;
    double cos_t = std::sqrt(1 - sin_t2);
    double rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
    double rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
    return FresnelAmplitudes{rs, rp};
}

double fresnel_dielectric(double cos_i, double n1, double n2) {
    auto a = fresnel_amplitudes(cos_i, n1, n2);
    if (!a) return 1;
    return (a->rs * a->rs + a->rp * a->rp) / 2;  // (15.13), (15.14)
}

}  // namespace snell
