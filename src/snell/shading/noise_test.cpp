// Perlin noise and its textures against the properties that define them: zero on the
// lattice with the hashed gradient's slope there, bounded, periodic every 256 units,
// smooth across cells; the octave sums built from it exactly as their formulas say.
#include "snell/shading/noise.h"

#include <gtest/gtest.h>

#include <cmath>

#include "snell/math/random.h"

namespace snell {
namespace {

Point3 scaled(const Point3& p, double k) { return {p.x * k, p.y * k, p.z * k}; }

TEST(Noise, IsZeroOnTheLatticeWithAGradientEdgeSlope) {
    Rng rng(61);
    for (int k = 0; k < 200; ++k) {
        Point3 q{std::floor(rng.uniform() * 600 - 300),
                 std::floor(rng.uniform() * 600 - 300),
                 std::floor(rng.uniform() * 600 - 300)};
        EXPECT_EQ(perlin_noise(q), 0);
        // Near a lattice point the noise is its gradient dotted with the offset: one of
        // the 12 directions (+-1, +-1, 0) and permutations, so each partial derivative
        // is -1, 0 or 1, and exactly two are non-zero.
        const double h = 1e-6;
        int nonzero = 0;
        for (int a = 0; a < 3; ++a) {
            Vector3 d;
            d[a] = h;
            double slope = (perlin_noise(q + d) - perlin_noise(q - d)) / (2 * h);
            double r = std::round(slope);
            EXPECT_NEAR(slope, r, 1e-6);
            EXPECT_LE(std::abs(r), 1);
            nonzero += r != 0;
        }
        EXPECT_EQ(nonzero, 2);
    }
}

TEST(Noise, IsBoundedPeriodicAndSmooth) {
    Rng rng(62);
    double lo = 0, hi = 0, sum = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
        Point3 p{rng.uniform() * 512 - 256, rng.uniform() * 512 - 256,
                 rng.uniform() * 512 - 256};
        double v = perlin_noise(p);
        lo = std::min(lo, v), hi = std::max(hi, v), sum += v;
        // Every 256 units along each axis the lattice's hash repeats.
        EXPECT_NEAR(perlin_noise(p + Vector3(256, -512, 768)), v, 1e-9);
        // Continuous, with bounded slope (at most sqrt(3) * 2 for unit gradients).
        Vector3 step{1e-4 * rng.uniform(), 1e-4 * rng.uniform(), 1e-4 * rng.uniform()};
        EXPECT_LE(std::abs(perlin_noise(p + step) - v), 4 * length(step));
    }
    EXPECT_GT(lo, -1.5);
    EXPECT_LT(hi, 1.5);
    EXPECT_LT(lo, -0.4);  // it does vary, on both sides of 0,
    EXPECT_GT(hi, 0.4);
    EXPECT_NEAR(sum / n, 0, 0.02);  // around a mean of 0
}

TEST(Noise, OctaveSumsFollowTheirFormulas) {
    Rng rng(63);
    for (int k = 0; k < 100; ++k) {
        Point3 p{rng.uniform() * 40, rng.uniform() * 40, rng.uniform() * 40};
        double omega = rng.uniform();
        EXPECT_EQ(fbm(p, omega, 1), perlin_noise(p));
        double f3 = perlin_noise(p) + omega * perlin_noise(scaled(p, 1.99)) +
                    omega * omega * perlin_noise(scaled(p, 1.99 * 1.99));
        EXPECT_NEAR(fbm(p, omega, 3), f3, 1e-12);
        double t2 = std::abs(perlin_noise(p)) +
                    omega * std::abs(perlin_noise(scaled(p, 1.99))) + 0.2 * omega * omega;
        EXPECT_NEAR(turbulence(p, omega, 2), t2, 1e-12);
        EXPECT_NEAR(windy(p), std::abs(fbm(scaled(p, 0.1), 0.5, 3)) * fbm(p, 0.5, 6),
                    1e-12);
    }
}

TEST(Noise, TexturesReadTheirFrame) {
    // Without a transform: the object's own point; with one, the world point taken
    // into the texture's frame.
    NoiseTexture object(NoiseKind::kWrinkled, 4, 0.6, std::nullopt);
    Transform world_from_texture = Transform::scale(2, 3, 4);
    NoiseTexture placed(NoiseKind::kFbm, 5, 0.4, world_from_texture.inverse());
    IsectPoint at;
    at.object_point = Point3(0.3, 1.7, -2.2);
    at.point = Point3(4.1, -0.6, 9.3);
    EXPECT_EQ(object.evaluate(at).r, turbulence(at.object_point, 0.6, 4));
    EXPECT_NEAR(placed.evaluate(at).g, fbm(Point3(4.1 / 2, -0.6 / 3, 9.3 / 4), 0.4, 5),
                1e-12);
    // Means: turbulence is positive, fbm centred on 0.
    EXPECT_GT(object.average().r, 0.2);
    EXPECT_NEAR(placed.average().r, 0, 0.05);
}

}  // namespace
}  // namespace snell
