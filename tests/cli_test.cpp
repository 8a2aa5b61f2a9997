// The command line of the contract: render, info, --help, --version, exit statuses, and
// no output file touched by a failed run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "snell/image/image_io.h"
#include "test_util.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

std::string snell_cmd(const std::string& args) {
    return std::string(SNELL_BINARY) + " " + args;
}

std::string write_file(const std::string& name, const std::string& text) {
    std::string path = test::temp_dir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

const char* kScene = R"(version: 1
image: {width: 20, height: 10}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [2, 2, 5]}]
objects: [{type: sphere}]
)";

TEST(Cli, HelpAndVersion) {
    std::string out;
    EXPECT_EQ(test::run(snell_cmd("--help"), &out), 0);
    EXPECT_NE(out.find("render"), std::string::npos);
    EXPECT_NE(out.find("info"), std::string::npos);
    EXPECT_EQ(test::run(snell_cmd("--version"), &out), 0);
    EXPECT_NE(out.find("snell 0."), std::string::npos);
    EXPECT_EQ(test::run(snell_cmd("render --help"), &out), 0);
    EXPECT_NE(out.find("--accel"), std::string::npos);
}

TEST(Cli, BadCommandLinesExitWithTwo) {
    std::string out;
    EXPECT_EQ(test::run(snell_cmd("render --width 0"), &out), 2);
    EXPECT_EQ(test::run(snell_cmd("render --accel kdtree"), &out), 2);
    EXPECT_EQ(test::run(snell_cmd("frobnicate"), &out), 2);
    EXPECT_EQ(test::run(snell_cmd(""), &out), 2);
    EXPECT_EQ(test::run(snell_cmd("render -o out.bmp"), &out), 2);
    EXPECT_NE(out.find("out.bmp"), std::string::npos);
}

TEST(Cli, RendersEveryFormat) {
    std::string scene = write_file("s.yaml", kScene);
    for (const char* ext : {"png", "exr", "pfm", "ppm"}) {
        std::string out = test::temp_dir() + "/s." + ext, log;
        ASSERT_EQ(
            test::run(snell_cmd("render " + scene + " -o " + out + " --quiet"), &log), 0)
            << log;
        EXPECT_TRUE(fs::exists(out)) << ext;
        if (std::string(ext) != "ppm" && std::string(ext) != "pfm") {
            Image im = read_image(out);
            EXPECT_EQ(im.width, 20);
            EXPECT_EQ(im.height, 10);
        }
    }
}

TEST(Cli, OverridesAndStats) {
    std::string scene = write_file("s2.yaml", kScene);
    std::string out = test::temp_dir() + "/o.exr", log;
    ASSERT_EQ(
        test::run(
            snell_cmd("render " + scene + " -o " + out +
                      " --width 8 --height 4 --threads 1 --accel none --max-depth 2 "
                      "--samples 2 --seed 3 --stats"),
            &log),
        0)
        << log;
    Image im = read_image(out);
    EXPECT_EQ(im.width, 8);
    EXPECT_EQ(im.height, 4);
    EXPECT_NE(log.find("rays: primary 64"), std::string::npos) << log;  // 8 * 4 * 2 spp
    EXPECT_NE(log.find("rays per second"), std::string::npos);
    EXPECT_NE(log.find("accelerator: none, build"), std::string::npos);
}

TEST(Cli, DefaultOutputIsTheScenesName) {
    std::string dir = test::temp_dir() + "/named";
    fs::create_directories(dir);
    std::ofstream(dir + "/ball.yaml") << kScene;
    std::string log;
    ASSERT_EQ(
        test::run("cd " + dir + " && " + snell_cmd("render ball.yaml --quiet"), &log), 0)
        << log;
    EXPECT_TRUE(fs::exists(dir + "/ball.png"));
}

TEST(Cli, ABadSceneWritesNothingAndKeepsTheOldOutput) {
    std::string scene =
        write_file("bad.yaml",
                   "version: 1\ncamera: {position: [0,0,5], look_at: [0,0,0]}\n"
                   "objects: [{type: sphere, radius: -2}]\n");
    std::string out = test::temp_dir() + "/keep.png";
    std::ofstream(out) << "old image";
    std::string log;
    EXPECT_EQ(test::run(snell_cmd("render " + scene + " -o " + out), &log), 2);
    EXPECT_NE(log.find("bad.yaml:3:34: error: sphere.radius: expected a number > 0"),
              std::string::npos)
        << log;
    std::ifstream in(out);
    std::string s;
    std::getline(in, s);
    EXPECT_EQ(s, "old image");
}

TEST(Cli, AnUnwritableOutputFailsWithOne) {
    std::string scene = write_file("s3.yaml", kScene);
    std::string log;
    EXPECT_EQ(
        test::run(snell_cmd("render " + scene + " -o /nonexistent/dir/x.png --quiet"),
                  &log),
        1);
    EXPECT_NE(log.find("x.png"), std::string::npos) << log;
}

TEST(Cli, InfoPrintsCountsAndBounds) {
    std::string scene = write_file("info.yaml", R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [2, 2, 5]}, {type: directional, direction: [0, -1, 0]}]
objects:
  - {type: sphere, center: [1, 0, 0]}
  - {type: mesh, positions: [[0,0,0],[1,0,0],[1,1,0],[0,1,0]], indices: [[0,1,2,3]]}
  - {type: plane, point: [0, -1, 0]}
)");
    std::string log;
    ASSERT_EQ(test::run(snell_cmd("info " + scene), &log), 0) << log;
    EXPECT_NE(log.find("objects: 3"), std::string::npos) << log;
    EXPECT_NE(log.find("primitives: 4"), std::string::npos) << log;
    EXPECT_NE(log.find("triangles: 2"), std::string::npos) << log;
    EXPECT_NE(log.find("lights: 2"), std::string::npos) << log;
    EXPECT_NE(log.find("bounds: [0, -1, -1] - [2, 1, 1] (plus unbounded planes)"),
              std::string::npos)
        << log;
    EXPECT_EQ(test::run(snell_cmd("info " + test::temp_dir() + "/missing.yaml"), &log),
              2);
    EXPECT_NE(log.find("missing.yaml: error: cannot read the scene file"),
              std::string::npos)
        << log;
}

TEST(Cli, NoSceneRendersTheBuiltInDemo) {
    std::string dir = test::temp_dir() + "/demo";
    fs::create_directories(dir);
    std::string log;
    ASSERT_EQ(test::run("cd " + dir + " && " +
                            snell_cmd("render --width 32 --height 24 --quiet"),
                        &log),
              0)
        << log;
    EXPECT_TRUE(fs::exists(dir + "/whitted.png"));
}

}  // namespace
}  // namespace snell
