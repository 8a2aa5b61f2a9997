// snell against POV-Ray 3.7, an independent implementation of the same local model
// (ambient, Lambert, Phong highlights, mirror and refracted rays, shadows filtered by
// transparent surfaces): the five scenes of bench/povray/, each written in both
// languages, rendered by snell at 160x120 and compared with POV-Ray's images of the
// .pov twins (tests/golden/povray/, made by bench/povray/references.sh; one ray per
// pixel, no antialiasing, in both). Tolerance: at most 0.2% of the pixels may differ
// by more than 2 of 255 sRGB steps in some channel, and at most 0.05% by more than 32:
// a ray that grazes an edge deep in the glass scene's recursion can fall either way in
// two tracers' arithmetic (when this test was written: the four other scenes matched
// to 0/255 everywhere, the glass scene in all but 6 of 19,200 pixels).
#include <gtest/gtest.h>

#include <filesystem>

#include "snell/image/image_io.h"
#include "snell/io/scene_loader.h"
#include "test_util.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

TEST(PovRay, TheBenchScenesMatchPovRaysImages) {
    int scenes = 0;
    const std::string dir = test::source_dir() + "/bench/povray";
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".yaml") continue;
        ++scenes;
        const std::string name = entry.path().stem().string();
        SCOPED_TRACE(name);
        ASSERT_TRUE(fs::exists(dir + "/" + name + ".pov")) << "no POV-Ray twin";
        const std::string ref_path =
            test::source_dir() + "/tests/golden/povray/" + name + ".png";
        ASSERT_TRUE(fs::exists(ref_path)) << "run bench/povray/references.sh";
        auto scene = load_scene_file(entry.path().string());
        scene->options.width = 160;
        scene->options.height = 120;
        Image img = test::render_scene(*scene);
        Image ref = read_image(ref_path);
        ASSERT_EQ(ref.width, img.width);
        ASSERT_EQ(ref.height, img.height);
        int small = 0, large = 0, worst = 0;
        for (int d : test::srgb8_differences(img, ref)) {
            small += d > 2;
            large += d > 32;
            worst = std::max(worst, d);
        }
        EXPECT_LE(small, 0.002 * img.pixels.size()) << "worst difference " << worst;
        EXPECT_LE(large, 0.0005 * img.pixels.size()) << "worst difference " << worst;
        std::printf("%s: %d of %zu pixels differ by more than 2/255, worst by %d/255\n",
                    name.c_str(), small, img.pixels.size(), worst);
    }
    EXPECT_EQ(scenes, 5);
}

}  // namespace
}  // namespace snell
