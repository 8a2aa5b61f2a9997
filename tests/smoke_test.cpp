#include <gtest/gtest.h>

#include "snell/io/scene_loader.h"
#include "test_util.h"

namespace snell {

TEST(Demo, RendersSomething) {
    auto scene = load_scene_string(demo_scene_text(), "whitted.yaml", ".");
    scene->options.width = 64;
    scene->options.height = 48;
    Image f = test::render_scene(*scene);
    double sum = 0;
    for (const auto& c : f.pixels) sum += c.r + c.g + c.b;
    EXPECT_GT(sum, 0);
}

}  // namespace snell
