// Regression images: every example scene in scenes/ rendered small and compared with the
// reference in tests/golden/ (made by scripts/update-golden.sh, checked by eye). The
// analytic tests prove correctness; these catch unintended change anywhere.
// Tolerance: at most 1% of pixels may differ by more than 2 of 255 sRGB steps (glass
// seen at grazing angles is chaotic), and no more than 0.1% by more than 32. Scenes
// render at most 16 samples per pixel here and in the script.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "snell/image/image_io.h"
#include "snell/io/scene_loader.h"
#include "snell/render/renderer.h"
#include "test_util.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

constexpr int kGoldenWidth = 160;
constexpr int kGoldenSamples = 16;

// The example scenes' names (scenes/*.yaml), sorted: one test each, so that a failure
// names its scene and CTest spreads the renders over the cores.
std::vector<std::string> example_scenes() {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(test::source_dir() + "/scenes"))
        if (entry.path().extension() == ".yaml")
            names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

class Golden : public testing::TestWithParam<std::string> {};

TEST_P(Golden, MatchesItsReference) {
    const std::string& name = GetParam();
    std::string golden = test::source_dir() + "/tests/golden/" + name + ".png";
    ASSERT_TRUE(fs::exists(golden))
        << "no reference image " << golden << ": run scripts/update-golden.sh";
    auto scene = load_scene_file(test::source_dir() + "/scenes/" + name + ".yaml");
    int w = kGoldenWidth, h = kGoldenWidth * scene->options.height / scene->options.width;
    scene->options.width = w;
    scene->options.height = h;
    // Path-traced scenes at a few samples: the image is deterministic, so this
    // catches change as surely as a converged one, at a fraction of the time.
    scene->options.samples = std::min(scene->options.samples, kGoldenSamples);
    Image f = test::render_scene(*scene);
    Image ref = read_image(golden);
    ASSERT_EQ(ref.width, w);
    ASSERT_EQ(ref.height, h);
    int small = 0, large = 0;
    for (int d : test::srgb8_differences(f, ref)) {
        small += d > 2;
        large += d > 32;
    }
    EXPECT_LE(small, 0.01 * f.pixels.size());
    EXPECT_LE(large, 0.001 * f.pixels.size());
}

INSTANTIATE_TEST_SUITE_P(ExampleScenes, Golden, testing::ValuesIn(example_scenes()),
                         [](const testing::TestParamInfo<std::string>& info) {
                             std::string id = info.param;
                             for (char& c : id)
                                 if (!std::isalnum(static_cast<unsigned char>(c)))
                                     c = '_';
                             return id;
                         });

TEST(GoldenSet, EveryExampleSceneIsCovered) {
    // Each scene has its reference, and no reference outlives its scene.
    auto names = example_scenes();
    EXPECT_GE(names.size(), 8u);
    for (const auto& entry :
         fs::directory_iterator(test::source_dir() + "/tests/golden")) {
        if (entry.path().extension() != ".png") continue;
        EXPECT_TRUE(
            std::binary_search(names.begin(), names.end(), entry.path().stem().string()))
            << entry.path() << " has no scene in scenes/";
    }
}

}  // namespace
}  // namespace snell
