// The phase function and the homogeneous medium: Henyey-Greenstein's density integrates
// to one and its sampler follows it (chi-square), and distance sampling estimates
// Beer-Lambert transmittance and the scattered fraction without bias in every channel.
#include "snell/media/medium.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "snell/io/vdb_reader.h"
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
        double u1 = rng.uniform(), u2 = rng.uniform();
        auto s = m.sample(tmax, u1, u2);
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
    // A channel that neither absorbs nor scatters emits nothing, even over an infinite
    // distance (not 0 * inf).
    Medium clear("c", Color(1, 1, 0), Color(0), 0, Color(1));
    Color far = clear.emission(kInfinity);
    EXPECT_EQ(far[2], 0);
    EXPECT_DOUBLE_EQ(far[0], 1);
}

// A grid whose density rises linearly from 0 to 1 along x across the box [0, 1]^3.
std::shared_ptr<DensityGrid> ramp(int n) {
    auto g = std::make_shared<DensityGrid>();
    g->nx = g->ny = g->nz = n;
    g->box = Bounds3(Point3(0, 0, 0));
    g->box.extend(Point3(1, 1, 1));
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) g->values.push_back(float(x) / (n - 1));
    g->max_value = 1;
    return g;
}

TEST(DensityGrid, InterpolatesTrilinearlyAndIsZeroOutside) {
    DensityGrid g;
    g.nx = 2, g.ny = 2, g.nz = 2;
    g.box = Bounds3(Point3(0, 0, 0));
    g.box.extend(Point3(2, 4, 8));
    g.values = {0, 1, 2, 3, 4, 5, 6, 7};  // x fastest: v = x + 2y + 4z at the corners
    g.max_value = 7;
    EXPECT_DOUBLE_EQ(g.at(Point3(0, 0, 0)), 0);
    EXPECT_DOUBLE_EQ(g.at(Point3(2, 4, 8)), 7);
    EXPECT_DOUBLE_EQ(g.at(Point3(1, 2, 4)), 3.5);  // the centre: the mean
    EXPECT_DOUBLE_EQ(g.at(Point3(0.5, 1, 6)), 0.25 + 0.5 + 3);
    EXPECT_EQ(g.at(Point3(-0.01, 1, 1)), 0);
    EXPECT_EQ(g.at(Point3(1, 4.01, 1)), 0);
}

TEST(DensityGrid, RatioAndDeltaTrackingAgreeWithTheOpticalDepth) {
    // Along x through the ramp the optical depth is sigma_t / 2: T = exp(-sigma_t / 2).
    Medium m("smoke", Color(0.5, 1, 0.2), Color(0.5, 1, 2.8), 0, Color(0), ramp(9));
    Ray r(Point3(-1, 0.3, 0.6), Vector3(1, 0, 0));
    Rng rng(21);
    auto u = [&] { return rng.uniform(); };
    Color ratio, delta;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        ratio += m.transmittance_ray(r, 3, u);
        delta += m.transmittance_delta(r, 3, u);
    }
    for (int c = 0; c < 3; ++c) {
        double expect = std::exp(-m.sigma_t()[c] / 2);
        EXPECT_NEAR(ratio[c] / n, expect, 0.01 * expect)
            << "ratio tracking, channel " << c;
        EXPECT_NEAR(delta[c] / n, expect, 0.02 * expect)
            << "delta tracking, channel " << c;
    }
    // Stopping short of the box, or missing it, transmits everything.
    EXPECT_EQ(m.transmittance_ray(r, 0.9, u), Color(1));
    EXPECT_EQ(m.transmittance_ray(Ray(Point3(-1, 2, 0.5), Vector3(1, 0, 0)), 9, u),
              Color(1));
}

TEST(DensityGrid, DeltaTrackingScattersAsTheDensityDoes) {
    // The weighted probability of scattering before leaving the ramp, per channel:
    // the integral of sigma_s d(x) exp(-sigma_t X(x)) dx with X(x) = x^2 / 2.
    Medium m("smoke", Color(0.3, 0.1, 0.6), Color(0.9, 1.7, 0.4), 0, Color(0), ramp(5));
    Ray r(Point3(-1, 0.5, 0.5), Vector3(1, 0, 0));
    Rng rng(22);
    auto u = [&] { return rng.uniform(); };
    Color scattered, emitted;
    const int n = 300000;
    for (int i = 0; i < n; ++i) {
        auto s = m.sample_ray(r, 3, u, &emitted);
        if (s.scattered && s.weight.max_component() > 0) {
            ASSERT_GE(s.t, 1.0);
            ASSERT_LE(s.t, 2.0);
            scattered += s.weight;
        }
    }
    for (int c = 0; c < 3; ++c) {
        const int k = 100000;
        double expect = 0;
        for (int i = 0; i < k; ++i) {
            double x = (i + 0.5) / k;
            expect += m.sigma_s()[c] * x * std::exp(-m.sigma_t()[c] * x * x / 2) / k;
        }
        EXPECT_NEAR(scattered[c] / n, expect, 0.02 * expect) << "channel " << c;
    }
}

// A puff of smoke in one corner of the box [0, 2]^3 (a Gaussian of density 1 at its
// centre), zero elsewhere: most majorant cells are empty.
std::shared_ptr<DensityGrid> puff(int n, uint64_t seed) {
    auto g = std::make_shared<DensityGrid>();
    g->nx = n, g->ny = n + 3, g->nz = n - 2;
    g->box = Bounds3(Point3(0, 0, 0));
    g->box.extend(Point3(2, 2, 2));
    Rng rng(seed);
    for (int z = 0; z < g->nz; ++z)
        for (int y = 0; y < g->ny; ++y)
            for (int x = 0; x < g->nx; ++x) {
                Point3 p(2.0 * x / (g->nx - 1), 2.0 * y / (g->ny - 1),
                         2.0 * z / (g->nz - 1));
                double r2 = length_squared(p - Point3(1.4, 0.6, 1.3));
                double v =
                    r2 < 0.36 ? std::exp(-8 * r2) * (0.8 + 0.4 * rng.uniform()) : 0;
                g->values.push_back(float(v));
            }
    g->max_value = *std::max_element(g->values.begin(), g->values.end());
    return g;
}

// Every cell bounds the density everywhere inside it; a ray's segments tile its span in
// the box in order, and each bounds the density along it.
TEST(MajorantGrid, BoundsTheDensityInEveryCellAndAlongEveryRay) {
    for (auto layout : {DensityGrid::Layout::kCorners, DensityGrid::Layout::kVoxels})
        for (int n : {2, 5, 17, 40}) {
            const bool voxels = layout == DensityGrid::Layout::kVoxels;
            SCOPED_TRACE(n);
            SCOPED_TRACE(voxels ? "voxels" : "corners");
            auto g = puff(n + 1, 3 + n);
            g->layout = layout;
            MajorantGrid m = MajorantGrid::build(*g);
            // A cell per interval between corner points, per voxel; one point across,
            // one.
            EXPECT_EQ(m.res[0], std::min(voxels ? n + 1 : n, 16));
            EXPECT_EQ(m.res[2], std::clamp(voxels ? n - 1 : n - 2, 1, 16));
            Rng rng(90 + n);
            for (int i = 0; i < 4000; ++i) {
                Point3 p{2 * rng.uniform(), 2 * rng.uniform(), 2 * rng.uniform()};
                int c[3];
                for (int a = 0; a < 3; ++a)
                    c[a] = std::min(int(p[a] / 2 * m.res[a]), m.res[a] - 1);
                ASSERT_LE(g->at(p), m.at(c[0], c[1], c[2]) * (1 + 1e-6) + 1e-12);
            }
            float top = *std::max_element(m.bound.begin(), m.bound.end());
            EXPECT_EQ(top, g->max_value);
            for (int i = 0; i < 300; ++i) {
                Point3 o{-1 + 4 * rng.uniform(), -1 + 4 * rng.uniform(),
                         -1 + 4 * rng.uniform()};
                Vector3 d = normalize(Vector3{rng.uniform() - 0.5, rng.uniform() - 0.5,
                                              i % 7 == 0 ? 0.0 : rng.uniform() - 0.5});
                Ray r(o, d);
                double t0 = 0, t1 = 10;
                for (int a = 0; a < 3; ++a) {  // the ray's span in the box
                    double n0 = (0 - o[a]) / d[a], n1 = (2 - o[a]) / d[a];
                    if (n0 > n1) std::swap(n0, n1);
                    if (n0 > t0) t0 = n0;
                    if (n1 < t1) t1 = n1;
                }
                if (!(t0 < t1)) continue;
                MajorantSegments cells(m, r, t0, t1);
                double ta, tb, bound, at = t0;
                int segments = 0;
                while (cells.next(&ta, &tb, &bound)) {
                    ASSERT_DOUBLE_EQ(ta, at);
                    ASSERT_GE(tb, ta);
                    for (int k = 0; k < 8; ++k) {
                        double t = ta + (tb - ta) * (k + 0.5) / 8;
                        ASSERT_LE(g->at(o + d * t), bound * (1 + 1e-6) + 1e-9)
                            << "ray " << i << " segment " << segments;
                    }
                    at = tb;
                    ++segments;
                }
                EXPECT_DOUBLE_EQ(at, t1) << "ray " << i;
                EXPECT_LE(segments, m.res[0] + m.res[1] + m.res[2]);
            }
        }
}

// The optical depth of g's density along r over [0, length] (per unit sigma_t), by the
// midpoint rule over 20000 steps; world-space points.
double optical_depth(const DensityGrid& g, const Ray& r, double length) {
    double tau = 0;
    const int k = 20000;
    for (int i = 0; i < k; ++i)
        tau += g.at_world(r.at(length * (i + 0.5) / k)) * length / k;
    return tau;
}

// Ratio and delta tracking's sums over n rays against exp(-sigma_t tau), per channel,
// each within its relative and absolute tolerance.
void expect_transmittance(const Medium& m, double tau, const Color& ratio,
                          const Color& delta, int n, double ratio_rel, double ratio_abs,
                          double delta_rel, double delta_abs) {
    for (int c = 0; c < 3; ++c) {
        double expect = std::exp(-m.sigma_t()[c] * tau);
        EXPECT_NEAR(ratio[c] / n, expect, ratio_rel * expect + ratio_abs)
            << "ratio, channel " << c;
        EXPECT_NEAR(delta[c] / n, expect, delta_rel * expect + delta_abs)
            << "delta, channel " << c;
    }
}

// Through a sparse puff along oblique rays, ratio and delta tracking against the
// majorant cells give exp(-sigma_t tau), tau the optical depth integrated numerically,
// and delta tracking's scattering distances fall only where there is smoke.
TEST(MajorantGrid, TrackingThroughSparseSmokeMatchesTheOpticalDepth) {
    auto g = puff(33, 5);
    Medium m("puff", Color(0.4, 1.1, 0.2), Color(2.6, 1.9, 3.8), 0, Color(0), g);
    Rng rng(31);
    auto u = [&] { return rng.uniform(); };
    for (Vector3 d :
         {Vector3(1, 0.1, 0.45), Vector3(0.3, 1, 0.5), Vector3(1, -0.2, 0.1)}) {
        d = normalize(d);
        // Aim through the puff's centre from outside the box.
        Point3 centre(1.4, 0.6, 1.3);
        Ray r(centre - d * 3, d);
        double tau = optical_depth(*g, r, 6);
        ASSERT_GT(tau, 0.1);
        Color ratio, delta;
        const int n = 100000;
        for (int i = 0; i < n; ++i) {
            ratio += m.transmittance_ray(r, 6, u);
            delta += m.transmittance_delta(r, 6, u);
            Color e;
            auto s = m.sample_ray(r, 6, u, &e);
            if (s.scattered) {
                ASSERT_GT(g->at(r.origin + d * s.t), 0);
            }
        }
        expect_transmittance(m, tau, ratio, delta, n, 0.01, 1e-3, 0.03, 2e-3);
    }
}

// Values at voxel centres: between two centres the blend, within half a voxel of a face
// the edge value, past the faces nothing.
TEST(DensityGrid, VoxelsSitAtCellCentresAndHoldTheirEdgeValues) {
    DensityGrid g;
    g.nx = 2, g.ny = 1, g.nz = 1;
    g.box = Bounds3(Point3(0, 0, 0), Point3(2, 1, 1));
    g.layout = DensityGrid::Layout::kVoxels;
    g.values = {1, 3};
    g.max_value = 3;
    EXPECT_DOUBLE_EQ(g.at(Point3(0.5, 0.5, 0.5)), 1);
    EXPECT_DOUBLE_EQ(g.at(Point3(1.5, 0.5, 0.5)), 3);
    EXPECT_DOUBLE_EQ(g.at(Point3(1, 0.5, 0.5)), 2);
    EXPECT_DOUBLE_EQ(g.at(Point3(0.75, 0.5, 0.5)), 1.5);
    EXPECT_DOUBLE_EQ(g.at(Point3(0.1, 0.02, 0.99)), 1);  // held to the faces
    EXPECT_DOUBLE_EQ(g.at(Point3(2, 1, 0)), 3);
    EXPECT_EQ(g.at(Point3(2.01, 0.5, 0.5)), 0);
    EXPECT_EQ(g.at(Point3(1, -0.01, 0.5)), 0);
}

// The scene format's grid: `layout: voxels` puts the values at cell centres, and
// `transform` places the box in the world.
TEST(DensityGrid, LoadsItsLayoutAndPlacementFromYaml) {
    auto scene = test::scene_from(
        "version: 1\ncamera: {position: [0, 0, 9], look_at: [0, 0, 0]}\n"
        "media: {smoke: {type: grid, sigma_s: 1, min: [0, 0, 0], max: [2, 1, 1], "
        "resolution: [2, 1, 1], density: [1, 3], layout: voxels, transform: "
        "[{rotate_y: 90}, {translate: [0, 0, 5]}]}}\n"
        "objects: [{type: sphere, radius: 20, interior: smoke}]\n");
    const DensityGrid* g = scene->find_medium("smoke")->grid();
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->layout, DensityGrid::Layout::kVoxels);
    // Grid point (x, 0.5, 0.5) is at world (0.5, 0.5, 5 - x).
    EXPECT_NEAR(g->at_world(Point3(0.5, 0.5, 4.5)), 1, 1e-9);  // voxel 0's centre
    EXPECT_NEAR(g->at_world(Point3(0.5, 0.5, 3.5)), 3, 1e-9);  // voxel 1's
    EXPECT_NEAR(g->at_world(Point3(0.5, 0.5, 4.0)), 2, 1e-9);  // between them
    EXPECT_NEAR(g->at_world(Point3(0.9, 0.1, 4.9)), 1, 1e-9);  // held to the faces
    EXPECT_EQ(g->at_world(Point3(0.5, 0.5, 5.1)), 0);          // past them
    std::string e = test::load_error(
        "version: 1\nmedia: {s: {type: grid, min: [0, 0, 0], max: [1, 1, 1], resolution: "
        "[1, 1, 1], density: [1], layout: centred}}\nobjects: []\n");
    EXPECT_NE(e.find("layout"), std::string::npos) << e;
}

// A grid turned, sheared and moved in the world (its grid_from_world) is tracked in its
// own space: ratio and delta tracking along world rays give exp(-sigma_t tau), tau the
// optical depth of the density at world points, and its majorants bound it along them.
TEST(DensityGrid, APlacedGridIsTrackedInItsOwnSpace) {
    for (auto layout : {DensityGrid::Layout::kCorners, DensityGrid::Layout::kVoxels}) {
        auto g = puff(21, 9);
        g->layout = layout;
        Transform world_from_grid = Transform::translate({-3, 1, 0.5}) *
                                    Transform::rotate(50, normalize(Vector3(2, 1, -1))) *
                                    Transform::scale(1.5, 0.5, 1);
        g->grid_from_world = world_from_grid.inverse();
        Medium m("puff", Color(0.3, 0.9, 0.1), Color(2.2, 1.4, 3.1), 0, Color(0), g);
        Rng rng(int(layout) + 40);
        auto u = [&] { return rng.uniform(); };
        const Point3 centre = world_from_grid(Point3(1.4, 0.6, 1.3));
        for (Vector3 d : {Vector3(1, 0.2, 0.4), Vector3(-0.3, 1, 0.6)}) {
            d = normalize(d);
            Ray r(centre - d * 4, d);
            double tau = optical_depth(*g, r, 8);
            ASSERT_GT(tau, 0.1);
            Color ratio, delta;
            const int n = 60000;
            for (int i = 0; i < n; ++i) {
                ratio += m.transmittance_ray(r, 8, u);
                delta += m.transmittance_delta(r, 8, u);
            }
            expect_transmittance(m, tau, ratio, delta, n, 0.015, 1e-3, 0.04, 3e-3);
        }
    }
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// A density grid written as OpenVDB and read back through the scene format is the same
// grid: its resolution and values, and the same density at every point of the world.
TEST(VdbMedia, AGridWrittenAsVdbLoadsAsTheSameMedium) {
    if (!vdb_supported()) GTEST_SKIP() << "built without OpenVDB";
    DensityGrid g;
    g.nx = 4, g.ny = 3, g.nz = 2;
    g.box = Bounds3(Point3(-1, -0.5, -0.25), Point3(0.5, 0.5, 0.25));
    for (int i = 0; i < 24; ++i) g.values.push_back(float(1 + (i * 7) % 5));
    std::string path = test::temp_dir() + "/smoke.vdb";
    ASSERT_EQ(write_vdb_density(path, "density", g), "");
    auto scene_with = [&](const std::string& medium) {
        return "version: 1\nimage: {width: 6, height: 4}\n"
               "camera: {position: [0, 0, 3], look_at: [0, 0, 0], fov: 50}\n"
               "render: {integrator: volpath, samples: 16}\n"
               "media: {smoke: " +
               medium +
               "}\nlights: [{type: point, position: [0, 2, 2], intensity: 5}]\n"
               "objects: [{type: box, min: [-1, -0.5, -0.25], max: [0.5, 0.5, 0.25], "
               "interior: smoke}]\n";
    };
    std::string inline_grid =
        "{type: grid, sigma_s: 2, sigma_a: 0.5, min: [-1, -0.5, -0.25], max: [0.5, 0.5, "
        "0.25], resolution: [4, 3, 2], density: [";
    for (size_t i = 0; i < g.values.size(); ++i)
        inline_grid += (i ? ", " : "") + std::to_string(int(g.values[i]));
    inline_grid += "]}";
    auto a = test::scene_from(scene_with(inline_grid));
    auto b = test::scene_from(
        scene_with("{type: grid, sigma_s: 2, sigma_a: 0.5, file: " + path + "}"));
    const DensityGrid* ga = a->find_medium("smoke")->grid();
    const DensityGrid* gb = b->find_medium("smoke")->grid();
    ASSERT_TRUE(ga && gb);
    EXPECT_EQ(gb->nx, 4);
    EXPECT_EQ(gb->ny, 3);
    EXPECT_EQ(gb->nz, 2);
    EXPECT_EQ(gb->values, ga->values);
    // The file's grid lives in index space, placed by its transform: the same density
    // at every point of the world.
    Rng rng(7);
    for (int i = 0; i < 200; ++i) {
        Point3 p{-1.2 + 1.9 * rng.uniform(), -0.6 + 1.2 * rng.uniform(),
                 -0.3 + 0.6 * rng.uniform()};
        EXPECT_NEAR(gb->at_world(p), ga->at_world(p), 1e-5) << i;
    }
    // A turned and sheared grid keeps its placement through the file.
    g.grid_from_world = (Transform::rotate(40, normalize(Vector3(1, -1, 2))) *
                         Transform::scale(1, 2, 0.5))
                            .inverse();
    std::string turned = test::temp_dir() + "/turned.vdb";
    ASSERT_EQ(write_vdb_density(turned, "density", g), "");
    auto c = test::scene_from(scene_with("{type: grid, sigma_s: 2, file: " + turned +
                                         ", transform: [{translate: [0.1, 0.2, 0.3]}]}"));
    const DensityGrid* gc = c->find_medium("smoke")->grid();
    ASSERT_TRUE(gc);
    const Transform moved = Transform::translate({0.1, 0.2, 0.3});
    const Transform world_from_grid = g.grid_from_world.inverse();
    int inside = 0;
    for (int i = 0; i < 200; ++i) {
        // Points of the grid's own box (and a little past it), placed in the world.
        Point3 q{-1.1 + 1.7 * rng.uniform(), -0.6 + 1.2 * rng.uniform(),
                 -0.3 + 0.6 * rng.uniform()};
        Point3 p = world_from_grid(q);
        inside += g.at_world(p) > 0;
        EXPECT_NEAR(gc->at_world(moved(p)), g.at_world(p), 1e-5) << i;
    }
    EXPECT_GT(inside, 100);
    std::string e;
    // Mistakes: a grid name the file lacks, a box given beside the file, a missing file.
    e = test::load_error(
        scene_with("{type: grid, file: " + path + ", grid: temperature}"));
    EXPECT_NE(e.find("no float grid named 'temperature'"), std::string::npos) << e;
    e = test::load_error(scene_with("{type: grid, file: " + path + ", min: [0, 0, 0]}"));
    EXPECT_NE(e.find("gives the grid's box"), std::string::npos) << e;
    e = test::load_error(scene_with("{type: grid, file: nope.vdb}"));
    EXPECT_NE(e.find("cannot read it as OpenVDB"), std::string::npos) << e;
}

}  // namespace
}  // namespace snell
