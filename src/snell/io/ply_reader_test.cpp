#include <gtest/gtest.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "snell/io/mesh_io.h"
#include "snell/math/random.h"
#include "snell/util/memory_limit.h"
#include "test_util.h"

namespace snell {
namespace {

// A random mesh written as PLY in the given format by an independent writer.
struct Written {
    std::vector<std::array<float, 3>> pos, nrm;
    std::vector<std::vector<int>> faces;
};

Written random_mesh(uint64_t seed) {
    Rng rng(seed);
    Written w;
    int nv = 20;
    for (int i = 0; i < nv; ++i) {
        w.pos.push_back(
            {float(rng.uniform()), float(rng.uniform()), float(rng.uniform())});
        w.nrm.push_back({0, 0, 1});
    }
    for (int f = 0; f < 15; ++f) {
        int n = 3 + static_cast<int>(rng.uniform() * 3);  // triangles, quads, pentagons
        std::vector<int> face;
        for (int k = 0; k < n; ++k) face.push_back(static_cast<int>(rng.uniform() * nv));
        w.faces.push_back(face);
    }
    return w;
}

template <typename T>
void put(std::ofstream& f, T v, bool big) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big == (std::endian::native == std::endian::little))
        std::reverse(b, b + sizeof(T));
    f.write(b, sizeof(T));
}

std::string write_ply(const Written& w, const std::string& format) {
    std::string path = test::temp_dir() + "/mesh_" + format + ".ply";
    std::ofstream f(path, std::ios::binary);
    f << "ply\nformat " << format << " 1.0\ncomment written by the test\n";
    f << "element vertex " << w.pos.size() << "\n";
    f << "property float x\nproperty float y\nproperty float z\n";
    f << "property float nx\nproperty float ny\nproperty float nz\n";
    f << "property uchar red\n";  // ignored
    f << "element face " << w.faces.size()
      << "\nproperty list uchar int vertex_indices\n";
    f << "end_header\n";
    bool ascii = format == "ascii", big = format == "binary_big_endian";
    for (size_t i = 0; i < w.pos.size(); ++i) {
        if (ascii) {
            f << w.pos[i][0] << " " << w.pos[i][1] << " " << w.pos[i][2]
              << " 0 0 1 255\n";
        } else {
            for (float v : w.pos[i]) put(f, v, big);
            for (float v : w.nrm[i]) put(f, v, big);
            put<uint8_t>(f, 255, big);
        }
    }
    for (const auto& face : w.faces) {
        if (ascii) {
            f << face.size();
            for (int v : face) f << " " << v;
            f << "\n";
        } else {
            put<uint8_t>(f, static_cast<uint8_t>(face.size()), big);
            for (int v : face) put<int32_t>(f, v, big);
        }
    }
    return path;
}

class PlyFormats : public ::testing::TestWithParam<std::string> {};

TEST_P(PlyFormats, ReadsWhatWasWritten) {
    Written w = random_mesh(41);
    std::string path = write_ply(w, GetParam());
    MeshData m = read_ply(path, path);
    ASSERT_EQ(m.positions.size(), w.pos.size());
    ASSERT_EQ(m.normals.size(), w.pos.size());
    for (size_t i = 0; i < w.pos.size(); ++i)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.positions[i][k], w.pos[i][k], 1e-6);
    // Fan triangulation (v0, vi, vi+1) in file order.
    size_t t = 0;
    for (const auto& face : w.faces)
        for (size_t j = 2; j < face.size(); ++j, ++t) {
            ASSERT_LT(t, m.indices.size());
            EXPECT_EQ(m.indices[t][0], uint32_t(face[0]));
            EXPECT_EQ(m.indices[t][1], uint32_t(face[j - 1]));
            EXPECT_EQ(m.indices[t][2], uint32_t(face[j]));
        }
    EXPECT_EQ(t, m.indices.size());
}

INSTANTIATE_TEST_SUITE_P(All, PlyFormats,
                         ::testing::Values("ascii", "binary_little_endian",
                                           "binary_big_endian"));

// A gzip-compressed PLY (pbrt-v4 scenes ship .ply.gz), here of two gzip members as
// `cat a.gz b.gz` makes, reads as the PLY itself, in a scene too; a truncated or
// damaged one, or one that would decompress past the memory limit, is an error that
// names the file.
TEST(Ply, GzippedFilesReadAsThePlyItself) {
    Written w = random_mesh(42);
    std::string plain = write_ply(w, "binary_little_endian");
    std::ifstream in(plain, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)),
                      std::istreambuf_iterator<char>());
    std::string gz = test::temp_dir() + "/mesh.ply.gz";
    for (int member = 0; member < 2; ++member) {
        gzFile f = gzopen(gz.c_str(), member == 0 ? "wb" : "ab");
        ASSERT_NE(f, nullptr);
        size_t half = bytes.size() / 2, at = member == 0 ? 0 : half;
        size_t len = member == 0 ? half : bytes.size() - half;
        ASSERT_EQ(gzwrite(f, bytes.data() + at, unsigned(len)), int(len));
        gzclose(f);
    }
    MeshData a = read_ply(plain, plain), b = read_ply(gz, gz);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_EQ(a.indices, b.indices);
    auto scene = test::scene_from(
        "version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0]}\n"
        "objects: [{type: mesh, file: " +
        gz + "}]\n");
    EXPECT_EQ(scene->triangle_count(), a.indices.size());
    std::ifstream zin(gz, std::ios::binary);
    std::string packed((std::istreambuf_iterator<char>(zin)),
                       std::istreambuf_iterator<char>());
    auto error_of = [&](const std::string& data) {
        std::string bad = test::temp_dir() + "/bad.ply.gz";
        std::ofstream(bad, std::ios::binary) << data;
        try {
            read_ply(bad, bad);
        } catch (const MeshError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(error_of(packed.substr(0, packed.size() / 3))
                  .find("bad.ply.gz: error: the compressed data ends early"),
              std::string::npos);
    std::string damaged = packed;
    for (size_t i = 20; i < 60; ++i) damaged[i] = char(damaged[i] ^ 0x5a);
    EXPECT_NE(error_of(damaged).find("bad.ply.gz: error: damaged compressed data"),
              std::string::npos);
    uint64_t limit = memory_limit();
    set_memory_limit(1000);
    std::string e = error_of(packed);
    set_memory_limit(limit);
    EXPECT_NE(e.find("more than the memory limit"), std::string::npos) << e;
}

TEST(Ply, MalformedFilesAreErrorsWithTheirPlace) {
    std::string dir = test::temp_dir();
    auto expect = [&](const std::string& text, const std::string& fragment) {
        std::string path = dir + "/bad.ply";
        std::ofstream(path, std::ios::binary) << text;
        try {
            read_ply(path, "bad.ply");
            FAIL() << "no error for " << text;
        } catch (const MeshError& e) {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
                << e.what();
        }
    };
    expect("solid stl\n", "bad.ply:1: error: not a PLY file");
    expect("ply\nformat ascii 1.0\nelement vertex 3\nproperty floot x\nend_header\n",
           "bad.ply:4: error: unknown property type 'floot'");
    expect("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
           "no 'end_header'");
    // Truncated data: the header promises more than the file holds (caught before
    // anything is allocated for it), or a value is cut short.
    expect(
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n0 0 0\n",
        "bad.ply:8: error: the header declares 2 vertex items, but the 6 bytes left");
    expect(
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n0 0 0\n1 1 x\n",
        "bad.ply:9: error: expected a number");
    expect(
        "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
        "property float y\nproperty float z\nend_header\nabc",
        "bad.ply: error: at byte 115: the header declares 2 vertex items");
    expect(
        "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
        "vertex_indices\nend_header\n" +
            std::string(12, '\0') + "\x03",
        "the data ends early");
    // A header claiming 2^31 - 1 vertices over a few bytes: an error, not a 48 GB
    // allocation.
    expect(
        "ply\nformat binary_little_endian 1.0\nelement vertex 2147483647\nproperty "
        "float x\nproperty float y\nproperty float z\nend_header\n" +
            std::string(24, '\0'),
        "the header declares 2147483647 vertex items");
    // A NaN or fractional index in a binary list (float indices are legal PLY).
    auto face_with = [](float index) {
        std::string t =
            "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
            "property float y\nproperty float z\nelement face 1\nproperty list uchar "
            "float vertex_indices\nend_header\n" +
            std::string(36, '\0') + "\x03";
        for (float v : {0.f, 1.f, index}) t.append(reinterpret_cast<const char*>(&v), 4);
        return t;
    };
    expect(face_with(std::nanf("")), "face 0 names vertex NaN, but there are 3 vertices");
    expect(face_with(1.5f), "face 0 names vertex 1.5");
    expect("ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nend_header\n0\n",
           "lacks x, y or z");
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// An element with no properties holds no data whatever its count (the fuzzer's
// 2^63-item element once made the reader count to 2^63).
TEST(Ply, ElementsWithoutPropertiesAreSkipped) {
    MeshData m =
        read_ply(test::source_dir() + "/fuzz/regressions/ply/propertyless_element.ply",
                 "propertyless_element.ply");
    EXPECT_EQ(m.positions.size(), 3u);
    ASSERT_EQ(m.indices.size(), 1u);
    EXPECT_EQ(m.indices[0][2], 2u);
}

}  // namespace
}  // namespace snell
