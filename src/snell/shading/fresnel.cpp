#include "snell/shading/fresnel.h"

#include <algorithm>
#include <cmath>
#include <complex>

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

namespace snell {

double fresnel_complex(double cos_i, double eta, double k) {
    // |r_s|^2 and |r_p|^2 for a complex index n = eta + i k (Born and Wolf; the
    // formulation of pbrt-v4's FrComplex with std::complex).
    using C = std::complex<double>;
    cos_i = std::clamp(cos_i, 0.0, 1.0);
    C n(eta, k);
    double sin2_i = 1 - cos_i * cos_i;
    C sin2_t = sin2_i / (n * n);
    C cos_t = std::sqrt(C(1) - sin2_t);
    C rs = (cos_i - n * cos_t) / (cos_i + n * cos_t);
    C rp = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    return (std::norm(rs) + std::norm(rp)) / 2;
}

Color fresnel_complex(double cos_i, const Color& eta, const Color& k) {
    return {fresnel_complex(cos_i, eta.r, k.r), fresnel_complex(cos_i, eta.g, k.g),
            fresnel_complex(cos_i, eta.b, k.b)};
}

double fresnel_diffuse_reflectance(double eta) {
    // Gauss-Legendre is poor across the kink at the critical angle, so the integral is
    // split there (the reflectance is 1 beyond it) and each part is integrated with
    // Simpson's rule in mu^2, where the integrand is smooth.
    double mu_c = 0;  // cosine of the critical angle, 0 when there is none
    if (eta < 1) mu_c = std::sqrt(1 - eta * eta);
    auto f = [eta](double mu) { return fresnel_dielectric(mu, 1.0, eta); };
    // 2 int F mu dmu = int F d(mu^2).
    const int n = 20000;
    double a = mu_c * mu_c, b = 1, h = (b - a) / n, s = 0;
    for (int i = 0; i <= n; ++i) {
        double x = a + i * h;
        double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        s += w * f(std::sqrt(x));
    }
    return a + s * h / 3;
}

}  // namespace snell
