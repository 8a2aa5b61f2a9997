// The display transform of 8-bit outputs: exposure in stops, the tone curves' published
// values and shapes; linear outputs untouched.
#include "snell/image/tonemap.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "snell/image/image_io.h"
#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

TEST(ToneMap, ClampIsTheIdentityOnZeroToOne) {
    DisplayTransform d;
    Rng rng(3);
    for (int i = 0; i < 1000; ++i) {
        Color c{rng.uniform(), rng.uniform(), rng.uniform()};
        EXPECT_EQ(d.apply(c), c);
    }
    EXPECT_EQ(d.apply(Color(2, -1, 0.5)), Color(1, 0, 0.5));
}

TEST(ToneMap, ExposureIsPowersOfTwo) {
    DisplayTransform d;
    d.exposure = 1;
    EXPECT_EQ(d.apply(Color(0.25)), Color(0.5));
    d.exposure = -2;
    EXPECT_EQ(d.apply(Color(0.8)), Color(0.2));
}

TEST(ToneMap, ReinhardMapsLuminanceLToLOverOnePlusL) {
    DisplayTransform d;
    d.tonemap = ToneMap::kReinhard;
    for (double l : {0.1, 1.0, 3.0, 100.0}) {
        Color out = d.apply(Color(l));
        EXPECT_NEAR(out.g, l / (1 + l), 1e-12) << l;
        EXPECT_NEAR(out.r, out.b, 1e-12);
    }
    // The hue is kept below 1: a colour is scaled, not desaturated.
    Color c(0.4, 0.2, 0.1), out = d.apply(c);
    EXPECT_NEAR(out.r / out.g, 2, 1e-12);
    EXPECT_NEAR(out.g / out.b, 2, 1e-12);
    EXPECT_EQ(d.apply(Color(0)), Color(0));
}

TEST(ToneMap, FilmicIsNarkowiczsAcesFit) {
    DisplayTransform d;
    d.tonemap = ToneMap::kFilmic;
    auto f = [](double x) {
        return (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14);
    };
    EXPECT_NEAR(d.apply(Color(0.18)).g, f(0.18), 1e-12);  // mid grey
    EXPECT_NEAR(d.apply(Color(1)).g, 2.54 / 3.16, 1e-12);
    EXPECT_EQ(d.apply(Color(1e6)).g, 1);
    EXPECT_EQ(d.apply(Color(0)).g, 0);
    // Monotone over the range that matters.
    double prev = -1;
    for (double x = 0; x < 20; x += 0.01) {
        double y = d.apply(Color(x)).g;
        EXPECT_GE(y, prev);
        prev = y;
    }
}

TEST(ToneMap, NamesRoundTrip) {
    for (const char* n : tonemap_names()) EXPECT_TRUE(tonemap_from_name(n)) << n;
    EXPECT_FALSE(tonemap_from_name("aces"));
}

// A PNG shows the transform; an EXR of the same image holds the radiance exactly.
TEST(ToneMap, OnlyEightBitOutputsAreTransformed) {
    Image im(4, 1);
    im.pixels = {Color(0.05), Color(0.5), Color(2), Color(8)};
    DisplayTransform d;
    d.exposure = -1;
    d.tonemap = ToneMap::kFilmic;
    std::string dir = test::temp_dir();
    write_image(im, dir + "/t.png", {}, d);
    write_image(im, dir + "/t.exr", {}, d);
    Image png = read_image(dir + "/t.png"), exr = read_image(dir + "/t.exr");
    for (int x = 0; x < 4; ++x) {
        EXPECT_NEAR(png.at(x, 0).g, d.apply(im.at(x, 0)).g, 0.01) << x;
        EXPECT_FLOAT_EQ(exr.at(x, 0).g, im.at(x, 0).g) << x;
    }
}

}  // namespace
}  // namespace snell
