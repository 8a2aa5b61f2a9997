#include "snell/shading/fresnel.h"

#include <gtest/gtest.h>

#include <cmath>

#include "snell/math/random.h"

namespace snell {
namespace {

TEST(Fresnel, NormalIncidenceOnGlassReflectsFourPercent) {
    EXPECT_NEAR(fresnel_dielectric(1, 1, 1.5), 0.04, 1e-12);
    EXPECT_NEAR(fresnel_dielectric(1, 1.5, 1), 0.04, 1e-12);
    // ((n - 1) / (n + 1))^2 for water.
    EXPECT_NEAR(fresnel_dielectric(1, 1, 1.333), std::pow(0.333 / 2.333, 2), 1e-12);
}

TEST(Fresnel, ParallelReflectanceVanishesAtBrewstersAngle) {
    for (double n2 : {1.33, 1.5, 2.4}) {
        double theta_b = std::atan(n2);
        auto a = fresnel_amplitudes(std::cos(theta_b), 1, n2);
        ASSERT_TRUE(a);
        EXPECT_NEAR(a->rp, 0, 1e-12);
        EXPECT_GT(std::abs(a->rs), 0.1);
    }
}

TEST(Fresnel, TotalInternalReflectionPastTheCriticalAngle) {
    double critical = std::asin(1 / 1.5);  // (15.4)
    EXPECT_DOUBLE_EQ(fresnel_dielectric(std::cos(critical + 0.01), 1.5, 1), 1);
    EXPECT_LT(fresnel_dielectric(std::cos(critical - 0.01), 1.5, 1), 1);
    EXPECT_FALSE(refract({std::sin(critical + 0.01), -std::cos(critical + 0.01), 0},
                         Normal3(0, 1, 0), 1.5, 1));
}

TEST(Fresnel, ReflectanceAndTransmittanceOfEachPolarizationSumToOne) {
    // T from the transmission amplitudes of 15.12 with the beam-area factor (slide 19):
    // T = (n2 cos t) / (n1 cos i) * t^2, so that R + T = 1 for each polarization.
    Rng rng(31);
    for (int i = 0; i < 1000; ++i) {
        double n1 = 1 + rng.uniform(), n2 = 1 + rng.uniform();
        double cos_i = rng.uniform();
        double sin_t = n1 / n2 * std::sqrt(1 - cos_i * cos_i);
        if (sin_t >= 1) continue;
        double cos_t = std::sqrt(1 - sin_t * sin_t);
        double ts = 2 * n1 * cos_i / (n1 * cos_i + n2 * cos_t);
        double tp = 2 * n1 * cos_i / (n2 * cos_i + n1 * cos_t);
        double factor = (n2 * cos_t) / (n1 * cos_i);
        auto a = fresnel_amplitudes(cos_i, n1, n2);
        ASSERT_TRUE(a);
        EXPECT_NEAR(a->rs * a->rs + factor * ts * ts, 1, 1e-9);
        EXPECT_NEAR(a->rp * a->rp + factor * tp * tp, 1, 1e-9);
        double r = fresnel_dielectric(cos_i, n1, n2);
        EXPECT_NEAR(r, (a->rs * a->rs + a->rp * a->rp) / 2, 1e-15);
        EXPECT_GE(r, 0);
        EXPECT_LE(r, 1);
    }
}

TEST(Refraction, ObeysSnellsLaw) {
    Rng rng(32);
    for (int i = 0; i < 1000; ++i) {
        double n1 = 1 + rng.uniform(), n2 = 1 + rng.uniform();
        double theta = rng.uniform() * 1.5;
        double phi = rng.uniform() * 6.28;
        Vector3 d(std::sin(theta) * std::cos(phi), -std::cos(theta),
                  std::sin(theta) * std::sin(phi));
        Normal3 n(0, 1, 0);
        auto t = refract(d, n, n1, n2);
        double sin_t = n1 / n2 * std::sin(theta);
        if (sin_t >= 1) {
            EXPECT_FALSE(t);
            continue;
        }
        ASSERT_TRUE(t);
        EXPECT_NEAR(length(*t), 1, 1e-12);
        double sin_out = std::sqrt(t->x * t->x + t->z * t->z);
        EXPECT_NEAR(n1 * std::sin(theta), n2 * sin_out, 1e-12);  // n1 sin i = n2 sin t
        EXPECT_LT(t->y, 0);  // continues through the interface
        // In the plane of incidence: the tangential parts are parallel.
        EXPECT_NEAR(d.x * t->z - d.z * t->x, 0, 1e-12);
    }
}

TEST(Reflection, MirrorsAboutTheNormal) {
    Vector3 r = reflect(normalize(Vector3(1, -1, 0)), Normal3(0, 1, 0));
    EXPECT_NEAR(r.x, std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(r.y, std::sqrt(0.5), 1e-15);
}

}  // namespace
}  // namespace snell
