#include "snell/shading/texture.h"

#include <gtest/gtest.h>

#include <cmath>

#include "snell/math/random.h"

namespace snell {
namespace {

IsectPoint at(double x, double y, double z) {
    IsectPoint i;
    i.object_point = {x, y, z};
    return i;
}

TEST(Texture, CheckerParityOfTheFloorSum) {
    auto a = std::make_shared<ConstantTexture>(Color(1)),
         b = std::make_shared<ConstantTexture>(Color(0));
    CheckerTexture c(a, b, 0.5);
    Rng rng(61);
    for (int i = 0; i < 1000; ++i) {
        double x = 10 * rng.uniform() - 5, y = 10 * rng.uniform() - 5,
               z = 10 * rng.uniform() - 5;
        long long s = (long long)std::floor(x / 0.5) + (long long)std::floor(y / 0.5) +
                      (long long)std::floor(z / 0.5);
        EXPECT_EQ(c.evaluate(at(x, y, z)).r, (s % 2 == 0) ? 1 : 0);
    }
    EXPECT_EQ(c.evaluate(at(0.1, 0.1, 0.1)).r, 1);   // cell (0,0,0): even
    EXPECT_EQ(c.evaluate(at(-0.1, 0.1, 0.1)).r, 0);  // floor(-0.2) = -1: odd
}

TEST(Texture, StripesFollowX) {
    auto a = std::make_shared<ConstantTexture>(Color(1)),
         b = std::make_shared<ConstantTexture>(Color(0));
    StripesTexture s(a, b, 2);
    EXPECT_EQ(s.evaluate(at(1.9, 7, 7)).r, 1);
    EXPECT_EQ(s.evaluate(at(2.1, 7, 7)).r, 0);
    EXPECT_EQ(s.evaluate(at(-0.1, 0, 0)).r, 0);
}

TEST(Texture, ImageIsBilinearRepeatingWithVUp) {
    auto im = std::make_shared<Image>();
    im->width = 2;
    im->height = 2;
    // Top row: 0, 1; bottom row: 2, 3.
    im->pixels = {Color(0), Color(1), Color(2), Color(3)};
    ImageTexture t(im);
    EXPECT_NEAR(t.lookup(0.25, 0.75).r, 0, 1e-12);   // texel centre, top-left
    EXPECT_NEAR(t.lookup(0.75, 0.25).r, 3, 1e-12);   // bottom-right
    EXPECT_NEAR(t.lookup(0.5, 0.75).r, 0.5, 1e-12);  // halfway between 0 and 1
    EXPECT_NEAR(t.lookup(1.25, 1.75).r, 0, 1e-12);   // repeats
    EXPECT_NEAR(t.lookup(0.5, 0.5).r, 1.5, 1e-12);   // centre: average of four
}

}  // namespace
}  // namespace snell
