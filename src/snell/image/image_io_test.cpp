#include "snell/image/image_io.h"

#include <gtest/gtest.h>
#include <jpeglib.h>
#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "snell/math/random.h"
#include "snell/util/memory_limit.h"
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

// to_srgb8 looks its code up in a table of thresholds: the same code as rounding the
// encoded value, at random values and at a few ulps around every code's boundary.
TEST(ImageIo, TheSrgbTableGivesTheRoundedCode) {
    auto exact = [](double x) {
        if (!(x > 0)) return 0;
        return static_cast<int>(std::lround(srgb_encode(x) * 255));
    };
    Rng rng(31);
    for (int i = 0; i < 200000; ++i) {
        double x = std::pow(10.0, -7 * rng.uniform());
        ASSERT_EQ(int(to_srgb8(x)), exact(x)) << x;
    }
    for (int k = 0; k < 256; ++k) {
        double b = srgb_decode((k + 0.5) / 255);
        for (int d = -4; d <= 4; ++d) {
            double x = b;
            for (int s = 0; s < std::abs(d); ++s)
                x = std::nextafter(x, d < 0 ? 0.0 : 2.0);
            ASSERT_EQ(int(to_srgb8(x)), exact(x)) << "near code " << k << ": " << x;
        }
    }
    EXPECT_EQ(to_srgb8(-1), 0);
    EXPECT_EQ(to_srgb8(std::nan("")), 0);
    EXPECT_EQ(to_srgb8(7), 255);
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

namespace snell {
namespace {

std::string write_bytes(const std::string& name, const std::string& bytes) {
    std::string path = test::temp_dir() + "/" + name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

TEST(ImageIo, AnImageWithoutPixelsIsAnError) {
    // A Radiance header declaring 0x0 (once a division by zero in the texture lookup).
    std::string path =
        write_bytes("zero.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 0\n");
    try {
        read_image(path);
        FAIL() << "no error";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find("zero.hdr"), std::string::npos) << e.what();
    }
}

// A PNG of 16000x16000 pixels that is only its header: the size is checked against the
// memory limit before anything is decoded.
// A damaged PNG whose chunk claims more bytes than the file has is an error (the image
// fuzzer's 96-byte file made stb_image allocate 2 GiB; libpng reads it chunk by chunk).
TEST(ImageIo, DamagedPngsAreErrors) {
    std::string path =
        test::source_dir() + "/fuzz/regressions/image/png_chunk_claims_a_gigabyte.png";
    try {
        read_image(path);
        FAIL() << "read a damaged PNG";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot read image '" + path + "': "),
                  std::string::npos)
            << e.what();
    }
    // A well-formed PNG still reads.
    Image ok = read_image(test::source_dir() + "/tests/data/blue_white.png");
    EXPECT_GT(ok.width, 0);
}

// A JPEG (written here with libjpeg, baseline, quality 95): left half orange, right half
// blue, decoded from sRGB within JPEG's error, top row first.
TEST(ImageIo, JpegIsDecodedFromSrgb) {
    const int w = 32, h = 16;
    std::vector<unsigned char> rgb(w * h * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            unsigned char* p = &rgb[(y * w + x) * 3];
            bool left = x < w / 2, top = y < h / 2;
            p[0] = left ? 240 : 20;
            p[1] = left ? 140 : 60;
            p[2] = left ? (top ? 30 : 90) : 200;
        }
    std::string path = test::temp_dir() + "/two.jpg";
    {
        FILE* f = std::fopen(path.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        jpeg_compress_struct c;
        jpeg_error_mgr err;
        c.err = jpeg_std_error(&err);
        jpeg_create_compress(&c);
        jpeg_stdio_dest(&c, f);
        c.image_width = w, c.image_height = h, c.input_components = 3;
        c.in_color_space = JCS_RGB;
        jpeg_set_defaults(&c);
        jpeg_set_quality(&c, 95, TRUE);
        jpeg_start_compress(&c, TRUE);
        while (c.next_scanline < c.image_height) {
            JSAMPROW row = &rgb[c.next_scanline * w * 3];
            jpeg_write_scanlines(&c, &row, 1);
        }
        jpeg_finish_compress(&c);
        jpeg_destroy_compress(&c);
        std::fclose(f);
    }
    Image im = read_image(path);
    ASSERT_EQ(im.width, w);
    ASSERT_EQ(im.height, h);
    auto decode = [](double v) {
        v /= 255;
        return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    };
    // Away from the edges (JPEG's 8x8 blocks ring there).
    for (auto [x, y] : {std::pair{3, 3}, {28, 3}, {3, 12}, {28, 12}}) {
        const unsigned char* p = &rgb[(y * w + x) * 3];
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(im.at(x, y)[c], decode(p[c]), 0.02) << x << " " << y << " " << c;
    }
    Image raw = read_image(path, false);  // a data texture: no sRGB decoding
    EXPECT_NEAR(raw.at(3, 3).r, 240 / 255.0, 0.02);
}

// A JPEG whose Huffman table counts more than 256 codes: stb_image wrote past its table
// (UBSan, found by the image fuzzer); libjpeg-turbo refuses it.
TEST(ImageIo, DamagedJpegsAreErrors) {
    std::string path =
        test::source_dir() + "/fuzz/regressions/image/jpeg_dht_overflow.jpg";
    try {
        read_image(path);
        FAIL() << "read a damaged JPEG";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot read image '" + path + "': "),
                  std::string::npos)
            << e.what();
    }
}

TEST(ImageIo, DeclaredSizesAreCheckedAgainstTheMemoryLimit) {
    auto be32 = [](uint32_t v) {
        return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    };
    std::string ihdr =
        "IHDR" + be32(16000) + be32(16000) + std::string("\x08\x02\0\0\0", 5);
    uint32_t crc = 0xffffffffu;  // CRC-32 of the chunk type and data
    for (unsigned char c : ihdr) {
        crc ^= c;
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1)));
    }
    std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + ihdr + be32(~crc);
    std::string path = write_bytes("huge.png", png);
    uint64_t old = memory_limit();
    set_memory_limit(1ull << 30);
    try {
        read_image(path);
        ADD_FAILURE() << "no error";
    } catch (const ImageError& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("16000x16000"), std::string::npos) << m;
        EXPECT_NE(m.find("memory limit of 1 GiB"), std::string::npos) << m;
    }
    set_memory_limit(old);
}

// A file size limit stands in for a full disk: the write fails, says so with the
// system's reason, and the image that was there is untouched.
TEST(ImageIo, AFullDiskFailsTheWriteAndKeepsTheOldFile) {
    std::string dir = test::temp_dir();
    for (const char* ext : {"png", "ppm", "pfm", "exr"}) {
        std::string path = dir + "/full." + ext;
        write_image(random_film(4, 4, 1), path);
        auto before = std::filesystem::file_size(path);
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit old{}, small{};
        getrlimit(RLIMIT_FSIZE, &old);
        small = old;
        small.rlim_cur = 1024;
        setrlimit(RLIMIT_FSIZE, &small);
        bool threw = false;
        try {
            write_image(random_film(200, 200, 2), path);  // far over 1 KiB
        } catch (const ImageError& e) {
            threw = true;
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        }
        setrlimit(RLIMIT_FSIZE, &old);
        EXPECT_TRUE(threw) << ext;
        EXPECT_EQ(std::filesystem::file_size(path), before) << ext;
        if (std::string(ext) == "png" || std::string(ext) == "exr") {
            EXPECT_EQ(read_image(path).width, 4) << ext;
        }
        for (const auto& e : std::filesystem::directory_iterator(dir))
            EXPECT_EQ(e.path().filename().string().find(".snell-"), std::string::npos)
                << e.path();
    }
}

TEST(ImageIo, TheSignalHandlerRemovesThePartialFile) {
    std::string path = write_bytes(".snell-partial.tmp", "half an image");
    {
        PartialOutput p(path);
        remove_partial_output();
    }
    EXPECT_FALSE(std::filesystem::exists(path));
    std::string kept = write_bytes("kept.tmp", "x");
    { PartialOutput p(kept); }
    remove_partial_output();  // nothing pending any more
    EXPECT_TRUE(std::filesystem::exists(kept));
}

}  // namespace
}  // namespace snell
