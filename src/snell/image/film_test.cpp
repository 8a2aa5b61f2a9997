// The film: exact sums that merge in any order, weights, AOVs; the reconstruction
// filters' importance sampling.
#include "snell/image/film.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "snell/image/filter.h"
#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

TEST(Film, SumsMergeExactlyInAnyOrderAndSplit) {
    // Samples of wildly different magnitudes: as doubles their sum depends on the order,
    // in fixed point it does not.
    Rng rng(7);
    std::vector<std::pair<Color, double>> samples;
    for (int i = 0; i < 400; ++i) {
        double m = std::pow(10.0, rng.uniform() * 12 - 6);
        samples.push_back(
            {Color{m * rng.uniform(), m, 1e-3 * rng.uniform()}, 0.5 + rng.uniform()});
    }
    Film whole(3, 2, kAovVariance);
    for (const auto& [L, w] : samples) whole.add_sample(1, 1, L, w);
    for (int split : {1, 57, 200, 399}) {
        Film a(3, 2, kAovVariance), b(3, 2, kAovVariance);
        for (int i = 0; i < split; ++i)
            a.add_sample(1, 1, samples[i].first, samples[i].second);
        for (int i = 399; i >= split; --i)  // the rest backwards
            b.add_sample(1, 1, samples[i].first, samples[i].second);
        Film ab = b;
        ab.merge(a);
        EXPECT_TRUE(ab == whole) << "split at " << split;
        EXPECT_EQ(ab.pixel(1, 1), whole.pixel(1, 1));
    }
    // The estimate is the weighted mean, to double precision.
    double sw = 0, sg = 0;
    for (const auto& [L, w] : samples) sw += w, sg += L.g * w;
    EXPECT_NEAR(whole.pixel(1, 1).g, sg / sw, 1e-12 * sg / sw);
    EXPECT_EQ(whole.sample_count(1, 1), 400u);
    EXPECT_EQ(whole.pixel(0, 0), Color(0));  // no weight: black
}

TEST(Film, VarianceLayerIsTheVarianceOfTheMean) {
    Film f(1, 1, kAovVariance | kAovDepth);
    const double v[] = {1, 2, 3, 4, 10};
    for (double x : v) {
        AovSample a;
        a.depth = x;
        f.add_sample(0, 0, Color(x), 1, &a);
    }
    auto layers = f.aov_layers();
    ASSERT_EQ(layers.size(), 2u);
    EXPECT_EQ(layers[0].name, "depth");
    EXPECT_NEAR(layers[0].image.at(0, 0).r, 4, 1e-12);
    // Sample variance (1+4+9+16+100 - 5*16)/4 = 12.5, of the mean 2.5.
    EXPECT_EQ(layers[1].name, "variance");
    EXPECT_NEAR(layers[1].image.at(0, 0).r, 2.5, 1e-9);
}

TEST(Filter, SamplesFollowTheFilterAndWeightsCorrectIt) {
    // For each filter: positions drawn by filter importance sampling, weighted by
    // f / pdf, estimate the integral of f g for a test function g; and the positions'
    // histogram follows |f|.
    for (const char* name :
         {"box", "triangle", "gaussian", "mitchell", "blackman_harris"}) {
        SCOPED_TRACE(name);
        auto f = make_filter(name, 0);
        double r = f->radius();
        Rng rng(11);
        const int n = 200000, bins = 20;
        double sum = 0, sum_g = 0;
        std::vector<double> observed(bins, 0), expected(bins, 0);
        for (int i = 0; i < n; ++i) {
            FilterSample s = f->sample({rng.uniform(), rng.uniform()});
            double x = s.p.x - 0.5, y = s.p.y - 0.5;
            ASSERT_LE(std::abs(x), r + 1e-12);
            sum += s.weight;
            sum_g += s.weight * (1 + x * x + 0.3 * y);
            observed[std::min(bins - 1, int((x + r) / (2 * r) * bins))] += 1;
        }
        // Reference integrals by quadrature.
        double I = 0, Ig = 0, Iabs = 0;
        const int q = 2000;
        std::vector<double> bin_abs(bins, 0);
        for (int i = 0; i < q; ++i)
            for (int j = 0; j < q; j += 10) {
                double x = -r + (i + 0.5) * 2 * r / q, y = -r + (j + 5) * 2 * r / q;
                double v = f->evaluate({x, y}) * (2 * r / q) * (2 * r / q) * 10;
                I += v;
                Ig += v * (1 + x * x + 0.3 * y);
                Iabs += std::abs(v);
                bin_abs[std::min(bins - 1, int((x + r) / (2 * r) * bins))] += std::abs(v);
            }
        // The density is |f| / integral |f|, so w = f / pdf has the mean integral f.
        EXPECT_NEAR(sum / n, I, 0.01 * I);
        EXPECT_NEAR(sum_g / sum, Ig / I, 0.01 * std::abs(Ig / I));
        for (int b = 0; b < bins; ++b) expected[b] = bin_abs[b] / Iabs * n;
        EXPECT_GT(test::chi_square_p(observed, expected), 1e-4);
    }
    // The default box of radius 1/2 leaves the pixel position untouched.
    auto box = make_filter("box", 0);
    FilterSample s = box->sample({0.123, 0.987});
    EXPECT_EQ(s.p.x, 0.123);
    EXPECT_EQ(s.p.y, 0.987);
    EXPECT_EQ(s.weight, 1);
}

}  // namespace
}  // namespace snell
