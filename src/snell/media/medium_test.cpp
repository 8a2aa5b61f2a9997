// The phase function and the homogeneous medium: Henyey-Greenstein's density integrates
// to one and its sampler follows it (chi-square), and distance sampling estimates
// Beer-Lambert transmittance and the scattered fraction without bias in every channel.
#include "snell/media/medium.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "snell/math/frame.h"
#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

TEST(HenyeyGreenstein, IntegratesToOne) {
    for (double g : {-0.9, -0.3, 0.0, 0.5, 0.95}) {
        HenyeyGreenstein hg{g};
        Vector3 wo = normalize(Vector3(0.3, -0.5, 0.8));
        // Midpoint rule over cos(theta) and phi about wo.
        Frame f = Frame::from_z(wo);
        const int n = 200000, m = 4;  // fine in cos: g = 0.95 peaks within 0.003
        double sum = 0;
        for (int i = 0; i < n; ++i) {
            double c = -1 + 2 * (i + 0.5) / n, s = std::sqrt(1 - c * c);
            for (int j = 0; j < m; ++j) {
                double phi = 2 * kPi * (j + 0.5) / m;
                sum += hg.p(wo, f.from_local({s * std::cos(phi), s * std::sin(phi), c}));
            }
        }
        EXPECT_NEAR(sum * (2.0 / n) * (2 * kPi / m), 1.0, 2e-3) << "g = " << g;
    }
}

TEST(HenyeyGreenstein, ForwardMeansAlongTheRay) {
    HenyeyGreenstein hg{0.7};
    Vector3 ray_dir(0, 0, 1), wo = -ray_dir;
    EXPECT_GT(hg.p(wo, ray_dir), 10 * hg.p(wo, wo));
    // The mean cosine between the incoming and the scattered direction is g.
    Rng rng(5);
    double mean = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i)
        mean += dot(ray_dir, hg.sample(wo, {rng.uniform(), rng.uniform()}, nullptr));
    EXPECT_NEAR(mean / n, 0.7, 5e-3);
}

TEST(HenyeyGreenstein, SamplesFollowTheDensity) {
    constexpr int kNt = 16, kNp = 16;
    for (double g : {-0.6, 0.0, 0.3, 0.9}) {
        SCOPED_TRACE("g = " + std::to_string(g));
        HenyeyGreenstein hg{g};
        Vector3 wo = normalize(Vector3(-0.2, 0.4, 0.9));
        Frame f = Frame::from_z(wo);
        Rng rng(9);
        std::vector<double> observed(kNt * kNp, 0), expected(kNt * kNp, 0);
        const int n = 200000;
        for (int i = 0; i < n; ++i) {
            double pdf;
            Vector3 wi = hg.sample(wo, {rng.uniform(), rng.uniform()}, &pdf);
            ASSERT_NEAR(pdf, hg.p(wo, wi), 1e-9 * pdf);
            Vector3 l = f.to_local(wi);
            int t = std::min(
                kNt - 1, static_cast<int>((std::clamp(l.z, -1.0, 1.0) + 1) / 2 * kNt));
            int p = std::min(kNp - 1, static_cast<int>((std::atan2(l.y, l.x) + kPi) /
                                                       (2 * kPi) * kNp));
            observed[t * kNp + p] += 1;
        }
        // Expected counts from the closed-form distribution of cos = dot(wo, wi),
        // F(x) = (1 - g^2) / (2 g) (1 / (1 - g) - 1 / sqrt(1 + g^2 + 2 g x)), uniform in
        // phi (the density's own integral, checked above, is too sharp to sum here).
        auto F = [&](double x) {
            if (std::abs(g) < 1e-3) return (x + 1) / 2;
            return (1 - g * g) / (2 * g) *
                   (1 / (1 - g) - 1 / std::sqrt(1 + g * g + 2 * g * x));
        };
        for (int t = 0; t < kNt; ++t)
            for (int p = 0; p < kNp; ++p)
                expected[t * kNp + p] =
                    (F(-1 + 2.0 * (t + 1) / kNt) - F(-1 + 2.0 * t / kNt)) / kNp * n;
        EXPECT_GT(test::chi_square_p(observed, expected), 0.0025);
    }
}

TEST(HomogeneousMedium, DistanceSamplingIsUnbiasedPerChannel) {
    // A chromatic medium: each channel's transmittance over tmax, and the probability of
    // scattering before tmax weighted by the albedo, estimated from the samples.
    Medium m("m", Color(0.2, 0.5, 1.0), Color(0.6, 0.1, 1.5), 0, Color(0));
    const double tmax = 1.3;
    Rng rng(3);
    Color through, scattered;
    const int n = 400000;
    for (int i = 0; i < n; ++i) {
        auto s = m.sample(tmax, rng.uniform(), rng.uniform());
        if (s.scattered) {
            ASSERT_LT(s.t, tmax);
            scattered += s.weight;
        } else {
            through += s.weight;
        }
    }
    Color tr = m.transmittance(tmax);
    for (int c = 0; c < 3; ++c) {
        double st = m.sigma_t()[c];
        EXPECT_NEAR(through[c] / n, std::exp(-st * tmax),
                    0.01 * std::exp(-st * tmax) + 2e-3);
        // E[weight; scattered] = integral of sigma_s exp(-sigma_t t) over [0, tmax].
        double expect = m.sigma_s()[c] / st * (1 - tr[c]);
        EXPECT_NEAR(scattered[c] / n, expect, 0.01 * expect + 2e-3) << "channel " << c;
    }
}

TEST(HomogeneousMedium, EmissionIsTheIntegralAlongTheRay) {
    Medium m("m", Color(0.5, 0, 2), Color(0.5, 1, 0), 0, Color(2, 3, 4));
    // Midpoint rule of Tr(s) sigma_a Le over [0, 1.7].
    const double d = 1.7;
    const int n = 100000;
    Color sum;
    for (int i = 0; i < n; ++i) {
        double s = (i + 0.5) / n * d;
        sum += m.transmittance(s) * Color(0.5, 0, 2) * Color(2, 3, 4) * (d / n);
    }
    Color e = m.emission(d);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c], sum[c], 1e-6);
    EXPECT_NEAR(m.emission(kInfinity)[0], 0.5 * 2 / 1.0, 1e-12);
}

}  // namespace
}  // namespace snell
