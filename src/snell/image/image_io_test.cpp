#include "snell/image/image_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

Image random_film(int w, int h, uint64_t seed) {
    Image f(w, h);
    Rng rng(seed);
    for (auto& c : f.pixels) c = {rng.uniform() * 2, rng.uniform(), rng.uniform() * 0.1};
    return f;
}

TEST(ImageIo, ExrKeepsTheLinearRadiance) {
    Image f = random_film(13, 7, 51);
    std::string path = test::temp_dir() + "/a.exr";
    write_image(f, path);
    Image im = read_image(path);
    ASSERT_EQ(im.width, 13);
    ASSERT_EQ(im.height, 7);
    for (size_t i = 0; i < f.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(float(im.pixels[i][c]), float(f.pixels[i][c]));  // exact float32
}

TEST(ImageIo, PfmIsBottomUpLittleEndianFloat) {
    Image f = random_film(5, 3, 52);
    std::string path = test::temp_dir() + "/a.pfm";
    write_image(f, path);
    std::ifstream in(path, std::ios::binary);
    std::string magic, scale;
    int w, h;
    in >> magic >> w >> h >> scale;
    in.get();
    EXPECT_EQ(magic, "PF");
    EXPECT_EQ(w, 5);
    EXPECT_EQ(h, 3);
    EXPECT_EQ(scale, "-1.0");
    std::vector<float> data(5 * 3 * 3);
    in.read(reinterpret_cast<char*>(data.data()), data.size() * 4);
    ASSERT_TRUE(in);
    // First row in the file is the image's bottom row.
    EXPECT_EQ(data[0], float(f.at(0, 2).r));
    EXPECT_EQ(data[3 * 5 * 2 + 3 * 4 + 1], float(f.at(4, 0).g));
}

TEST(ImageIo, PngIsSrgbEncoded) {
    EXPECT_EQ(to_srgb8(0), 0);
    EXPECT_EQ(to_srgb8(1), 255);
    EXPECT_EQ(to_srgb8(5), 255);    // clamped
    EXPECT_EQ(to_srgb8(0.5), 188);  // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354
    EXPECT_EQ(to_srgb8(0.001), 3);  // linear segment: 12.92 * 0.001 * 255 = 3.29
    for (int i = 0; i < 256; ++i) EXPECT_EQ(to_srgb8(srgb_decode(i / 255.0)), i);
    Image f(4, 2);
    f.at(1, 0) = Color(0.5, 0.2, 1);
    std::string path = test::temp_dir() + "/a.png";
    write_image(f, path);
    Image im = read_image(path);  // decoded back to linear
    EXPECT_NEAR(im.at(1, 0).r, srgb_decode(188 / 255.0), 1e-12);
    EXPECT_EQ(im.at(0, 0).r, 0);
}

TEST(ImageIo, PpmHasAnSrgbBody) {
    Image f(2, 1);
    f.at(0, 0) = Color(1, 0.5, 0);
    std::string path = test::temp_dir() + "/a.ppm";
    write_image(f, path);
    std::ifstream in(path, std::ios::binary);
    std::string header((std::istreambuf_iterator<char>(in)), {});
    ASSERT_EQ(header.substr(0, 11), "P6\n2 1\n255\n");
    EXPECT_EQ(static_cast<unsigned char>(header[11]), 255);
    EXPECT_EQ(static_cast<unsigned char>(header[12]), 188);
}

TEST(ImageIo, AFailedWriteLeavesTheExistingFileAlone) {
    std::string dir = test::temp_dir();
    std::string path = dir + "/keep.png";
    std::ofstream(path) << "precious";
    // An unknown extension fails before anything is written.
    EXPECT_THROW(write_image(Image(2, 2), dir + "/keep.bmp"), ImageError);
    // A folder that does not exist: nothing is created.
    EXPECT_THROW(write_image(Image(2, 2), dir + "/no/such/dir/x.png"), ImageError);
    std::ifstream in(path);
    std::string s;
    in >> s;
    EXPECT_EQ(s, "precious");
    // No temporary files are left behind.
    for (const auto& e : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".snell-"), std::string::npos);
}

}  // namespace
}  // namespace snell
