#include "snell/spectrum/sigmoid_fit.h"

#include <vector>

#include "snell/spectrum/color_space.h"
#include "snell/spectrum/spectrum.h"

namespace snell {
namespace {

constexpr double kWidth = kLambdaMax - kLambdaMin;

// The quadrature: at every nanometre, t and the weights that take a reflectance value
// there to its share of linear sRGB under unit-luminance D65 (trapezoid rule).
struct Quadrature {
    std::vector<double> t;
    std::vector<Color> w;
    Quadrature() {
        const CieTables& cie = cie_tables();
        Mat3 m = xyz_to_rgb(ColorSpace::kSrgb);
        const Spectrum& d65 = d65_unit();
        double norm = 1 / cie_y_integral();
        for (double nm = kLambdaMin; nm <= kLambdaMax; nm += 1) {
            double end = nm == kLambdaMin || nm == kLambdaMax ? 0.5 : 1.0;
            t.push_back((nm - kLambdaMin) / kWidth);
            w.push_back(m * Color(cie.x(nm), cie.y(nm), cie.z(nm)) *
                        (d65(nm) * end * norm));
        }
    }
};
const Quadrature& quadrature() {
    static const Quadrature q;
    return q;
}

// The RGB of c and its Jacobian with respect to c (columns: d/dc0, d/dc1, d/dc2).
Color eval(const SigmoidCoefficients& c, Mat3* jac) {
    const Quadrature& q = quadrature();
    Color rgb;
    Mat3 j;
    for (size_t s = 0; s < q.t.size(); ++s) {
        double t = q.t[s];
        double x = (c[0] * t + c[1]) * t + c[2];
        double d = 1 + x * x, rs = 1 / std::sqrt(d);
        double v = 0.5 + 0.5 * x * rs;
        rgb += q.w[s] * v;
        if (jac) {
            double dv = 0.5 * rs / d;  // S'(x) = 1 / (2 (1 + x^2)^(3/2))
            double g[3] = {dv * t * t, dv * t, dv};
            for (int i = 0; i < 3; ++i)
                for (int k = 0; k < 3; ++k) j.m[i][k] += q.w[s][i] * g[k];
        }
    }
    if (jac) *jac = j;
    return rgb;
}

double norm(const Color& c) { return std::sqrt(c.r * c.r + c.g * c.g + c.b * c.b); }

}  // namespace

SigmoidPolynomial to_nm(const SigmoidCoefficients& c) {
    // c0 t^2 + c1 t + c2 with t = (nm - a) / w, expanded in powers of nm.
    double a = kLambdaMin, w = kWidth;
    return {c[0] / (w * w), c[1] / w - 2 * c[0] * a / (w * w),
            c[0] * a * a / (w * w) - c[1] * a / w + c[2]};
}

Color sigmoid_rgb(const SigmoidCoefficients& c) { return eval(c, nullptr); }

SigmoidFit fit_sigmoid(const Color& rgb, const SigmoidCoefficients& start) {
    SigmoidCoefficients c = start;
    Mat3 jac;
    Color r = eval(c, &jac) - rgb;
    double err = norm(r);
    for (int it = 0; it < 60 && err > 1e-9; ++it) {
        Color step = jac.inverse() * r;
        if (!std::isfinite(step.r + step.g + step.b)) break;
        // Halve the step until the residual falls (the sigmoid saturates for colours
        // near the edge of what a reflectance can show, where full steps overshoot).
        bool improved = false;
        for (double f = 1; f > 1e-4; f *= 0.5) {
            SigmoidCoefficients n = {c[0] - f * step.r, c[1] - f * step.g,
                                     c[2] - f * step.b};
            Mat3 nj;
            Color nr = eval(n, &nj) - rgb;
            double ne = norm(nr);
            if (ne < err) {
                c = n, r = nr, jac = nj, err = ne, improved = true;
                break;
            }
        }
        if (!improved) break;
    }
    return {c, err};
}

}  // namespace snell
