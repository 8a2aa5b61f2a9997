// Samplers: every value a function of (seed, pixel, index, dimension); the stratified
// and Sobol samplers' stratification; the chapter's jittered sampler as it always was.
#include "snell/sampling/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "snell/sampling/sobol.h"
#include "snell/sampling/warp.h"
#include "test_util.h"

namespace snell {
namespace {

TEST(Sampler, EveryValueIsAFunctionOfPixelIndexAndDimension) {
    for (const char* name : {"independent", "stratified", "sobol"}) {
        SCOPED_TRACE(name);
        auto a = make_sampler(name, 16, 5, 64), b = make_sampler(name, 16, 5, 64);
        // b visits the samples in another order and draws different amounts in between.
        std::vector<std::vector<double>> seen;
        for (int i = 0; i < 16; ++i) {
            a->start_pixel_sample({3, 4}, i);
            std::vector<double> v;
            Point2 p = a->get_pixel_2d();
            v.push_back(p.x), v.push_back(p.y);
            for (int d = 0; d < 5; ++d) v.push_back(a->get_1d());
            Point2 q = a->get_2d();
            v.push_back(q.x), v.push_back(q.y);
            seen.push_back(v);
        }
        for (int i = 15; i >= 0; --i) {
            b->start_pixel_sample({9, 9}, 3);  // another pixel in between
            b->get_2d();
            b->start_pixel_sample({3, 4}, i);
            Point2 p = b->get_pixel_2d();
            EXPECT_EQ(p.x, seen[i][0]);
            EXPECT_EQ(p.y, seen[i][1]);
            for (int d = 0; d < 5; ++d) EXPECT_EQ(b->get_1d(), seen[i][2 + d]);
            Point2 q = b->get_2d();
            EXPECT_EQ(q.x, seen[i][7]);
            EXPECT_EQ(q.y, seen[i][8]);
        }
        // Another seed or pixel gives other numbers.
        auto c = make_sampler(name, 16, 6, 64);
        c->start_pixel_sample({3, 4}, 0);
        EXPECT_NE(c->get_pixel_2d().x, seen[0][0]);
    }
}

TEST(Sampler, SobolPrefixesAreNetsInEveryPairOfDimensions) {
    // The first 2^k samples of a pixel, and any aligned block of 2^k, put exactly one
    // point in each elementary interval of area 2^-k, for every shape 2^-a x 2^-(k-a).
    SobolSampler s(256, 9);
    for (int k : {2, 4, 6, 8})
        for (int block = 0; block < 3; ++block)
            for (int dim = 0; dim < 4; ++dim) {
                std::vector<Point2> pts;
                for (int i = 0; i < (1 << k); ++i) {
                    s.start_pixel_sample({7, 2}, uint64_t(block) * (1 << k) + i);
                    Point2 p;
                    for (int d = 0; d <= dim; ++d) p = s.get_2d();
                    pts.push_back(p);
                }
                for (int a = 0; a <= k; ++a) {
                    std::set<std::pair<int, int>> cells;
                    for (const Point2& p : pts)
                        cells.insert({int(p.x * (1 << a)), int(p.y * (1 << (k - a)))});
                    EXPECT_EQ(cells.size(), size_t(1) << k)
                        << "k " << k << " block " << block << " dim " << dim << " a "
                        << a;
                }
            }
}

TEST(Sampler, StratifiedPutsOneSampleInEachStratum) {
    for (int spp : {16, 12, 7}) {
        StratifiedSampler s(spp, 3);
        std::set<int> strata1d, strata2d;
        int nx = static_cast<int>(std::sqrt(double(spp)));
        while (spp % nx) --nx;
        int ny = spp / nx;
        for (int i = 0; i < spp; ++i) {
            s.start_pixel_sample({1, 1}, i);
            Point2 p = s.get_pixel_2d();
            strata2d.insert(int(p.x * nx) * 1000 + int(p.y * ny));
            strata1d.insert(int(s.get_1d() * spp));
        }
        EXPECT_EQ(strata2d.size(), size_t(spp));
        EXPECT_EQ(strata1d.size(), size_t(spp));
    }
}

TEST(Sampler, SamplesAreUniform) {
    // Each sampler's values over many pixels pass a chi-square test for uniformity, in
    // every dimension.
    for (const char* name : {"independent", "stratified", "sobol", "jittered"}) {
        SCOPED_TRACE(name);
        auto s = make_sampler(name, 16, 1, 100);
        std::vector<double> counts(64, 0), expected(64, 0);
        int n = 0;
        for (int px = 0; px < 100; ++px)
            for (int i = 0; i < 16; ++i, ++n) {
                s->start_pixel_sample({px, 0}, i);
                Point2 p = s->get_pixel_2d();
                Point2 q = s->get_2d();
                counts[int(p.x * 8) * 8 + int(p.y * 8)] += 0.5;
                counts[int(q.x * 8) * 8 + int(q.y * 8)] += 0.5;
            }
        for (double& e : expected) e = n / 64.0;
        EXPECT_GT(test::chi_square_p(counts, expected), 1e-3);
    }
}

TEST(Sobol, ScramblingIsABijectionThatKeepsDyadicIntervals) {
    // Owen scrambling maps each aligned dyadic interval onto one of the same length.
    for (uint32_t seed : {0u, 12345u, 0xdeadbeefu}) {
        std::set<uint32_t> images;
        for (uint32_t x = 0; x < 4096; ++x)
            images.insert(sobol::owen_scramble(x << 20, seed) >> 20);
        EXPECT_EQ(images.size(), 4096u);  // the top 12 bits permuted
        EXPECT_EQ(sobol::scrambled_dim0(77, seed),
                  sobol::owen_scramble(sobol::dim0(77), seed));
    }
    // Dimension 1 is Sobol's second: 0.5 at index 1, 0.75 at 2, 0.25 at 3.
    EXPECT_EQ(sobol::dim1(1), 1u << 31);
    EXPECT_EQ(sobol::dim1(2), 3u << 30);
    EXPECT_EQ(sobol::dim1(3), 1u << 30);
}

TEST(Warp, DistributionsSampleInProportionToTheirWeights) {
    std::vector<Real> f = {0, 1, 3, 0, 6, 0.5, 0, 2};
    Distribution1D d(f, -1, 3);
    EXPECT_NEAR(d.integral(), (1 + 3 + 6 + 0.5 + 2) * 0.5, 1e-12);
    std::vector<double> observed(8, 0), expected(8);
    Rng rng(3);
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        Real pdf;
        Real x = d.sample(rng.uniform(), &pdf);
        int bin = int((x + 1) / 0.5);
        ASSERT_GT(f[bin], 0) << "sampled a bin of zero weight";
        EXPECT_NEAR(pdf, d.pdf(x), 1e-12);
        observed[bin] += 1;
    }
    for (int i = 0; i < 8; ++i) expected[i] = n * d.pmf(i);
    EXPECT_GT(test::chi_square_p(observed, expected), 1e-3);
    // The density integrates to 1.
    double integral = 0;
    for (int i = 0; i < 8000; ++i)
        integral += d.pdf(-1 + (i + 0.5) * 4 / 8000.0) * 4 / 8000;
    EXPECT_NEAR(integral, 1, 1e-9);
}

}  // namespace
}  // namespace snell
