// The command line of the contract: render, info, --help, --version, exit statuses, and
// no output file touched by a failed run.
#include <gtest/gtest.h>

#include <algorithm>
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

// `snell info --list` prints what the registries hold; each object type it names is
// one the loader builds (a scene with it fails, if at all, on its own keys, never as
// an unknown type).
TEST(Cli, InfoListsTheRegistries) {
    std::string out;
    ASSERT_EQ(test::run(snell_cmd("info --list"), &out), 0) << out;
    EXPECT_NE(out.find("integrators: whitted, distributed, path"), std::string::npos)
        << out;
    EXPECT_NE(out.find("accelerators: "), std::string::npos) << out;
    size_t at = out.find("objects: ");
    ASSERT_NE(at, std::string::npos) << out;
    std::string names = out.substr(at + 9, out.find('\n', at) - at - 9);
    const std::string kScene =
        "version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0]}\n";
    int listed = 0;
    for (size_t b = 0; b < names.size();) {
        size_t e = std::min(names.find(", ", b), names.size());
        std::string type = names.substr(b, e - b);
        b = e + 2;
        ++listed;
        std::string err = test::load_error(kScene + "objects: [{type: " + type + "}]\n");
        EXPECT_EQ(err.find("unknown object type"), std::string::npos)
            << type << ": " << err;
        EXPECT_EQ(err.find("camera"), std::string::npos) << err;  // it got that far
    }
    EXPECT_GE(listed, 19);
    EXPECT_NE(test::load_error(kScene + "objects: [{type: sphre}]\n")
                  .find("unknown object type 'sphre' (did you mean 'sphere'?)"),
              std::string::npos);
    EXPECT_NE(out.find("materials: "), std::string::npos) << out;
    EXPECT_NE(out.find("lights: point, directional, spot, area, environment"),
              std::string::npos)
        << out;
    EXPECT_EQ(test::run(snell_cmd("info"), &out), 2);
}

// A cropped scene's size is its own: --width or --height would move its window.
TEST(Cli, ACroppedSceneKeepsItsSize) {
    std::string dir = test::temp_dir();
    std::string scene = dir + "/crop.yaml";
    std::ofstream(scene)
        << "version: 1\nimage: {width: 40, height: 30, crop_pixels: [4, 20, "
           "3, 15]}\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0]}\n"
           "objects: [{type: sphere}]\n";
    std::string out;
    EXPECT_EQ(test::run(snell_cmd("render " + scene + " --width 20 -o " + dir + "/a.png"),
                        &out),
              2);
    EXPECT_NE(out.find("crop window"), std::string::npos) << out;
    ASSERT_EQ(
        test::run(snell_cmd("render " + scene + " -o " + dir + "/b.png --quiet"), &out),
        0)
        << out;
    Image b = read_image(dir + "/b.png");
    EXPECT_EQ(b.width, 16);
    EXPECT_EQ(b.height, 12);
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

TEST(Cli, MisspeltCommandsAndOptionsGetTheNearestName) {
    std::string out;
    EXPECT_EQ(test::run(snell_cmd("rendr"), &out), 2);
    EXPECT_NE(out.find("unknown command 'rendr' (did you mean 'render'?)"),
              std::string::npos)
        << out;
    EXPECT_EQ(test::run(snell_cmd("render --widht 10"), &out), 2);
    EXPECT_NE(out.find("unknown option '--widht' (did you mean '--width'?)"),
              std::string::npos)
        << out;
    for (const char* seed : {"1e30", "-3", "99999999999999999999999", "x"}) {
        EXPECT_EQ(test::run(snell_cmd(std::string("render --seed ") + seed), &out), 2);
        EXPECT_NE(out.find("--seed: expected a whole number"), std::string::npos) << out;
    }
}

TEST(Cli, SeveralScenesAndStandardInput) {
    std::string a = write_file("first.yaml", kScene);
    std::string b = write_file("second.yaml", kScene);
    std::string dir = test::temp_dir() + "/many";
    std::string out;
    ASSERT_EQ(
        test::run(snell_cmd("render " + a + " " + b + " -o " + dir + " --quiet"), &out),
        0)
        << out;
    EXPECT_EQ(read_image(dir + "/first.png").width, 20);
    EXPECT_EQ(read_image(dir + "/second.png").width, 20);
    // One bad scene: the others still render, the status is the bad one's.
    std::string broken = write_file("broken.yaml", "version: 1\n");
    EXPECT_EQ(
        test::run(snell_cmd("render " + broken + " " + a + " -o " + dir + "/x"), &out),
        2);
    EXPECT_TRUE(fs::exists(dir + "/x/first.png"));
    EXPECT_EQ(test::run(snell_cmd("render " + a + " " + b + " -o one.png"), &out), 2);
    EXPECT_NE(out.find("names a folder"), std::string::npos) << out;
    std::string piped = test::temp_dir() + "/piped.png";
    ASSERT_EQ(test::run("cat " + a + " | " + snell_cmd("render - -o " + piped), &out), 0)
        << out;
    EXPECT_EQ(read_image(piped).height, 10);
}

TEST(Cli, AWarningForASceneWithoutLights) {
    std::string dark = write_file("dark.yaml",
                                  "version: 1\ncamera: {position: [0, 0, 5], "
                                  "look_at: [0, 0, 0]}\nobjects: [{type: "
                                  "sphere}]\n");
    std::string out;
    EXPECT_EQ(test::run(snell_cmd("render " + dark + " -o " + test::temp_dir() +
                                  "/dark.png --width 8 --height 8"),
                        &out),
              0);
    EXPECT_NE(out.find("warning: " + dark + " has no lights"), std::string::npos) << out;
    std::string lit = write_file("lit.yaml", kScene);
    EXPECT_EQ(
        test::run(snell_cmd("render " + lit + " -o " + test::temp_dir() + "/lit.png"),
                  &out),
        0);
    EXPECT_EQ(out.find("warning"), std::string::npos) << out;
}

// Adaptive antialiasing gives way to what the command line asks for (--samples > 1,
// --time-limit, --aov), with a note; a scene file that asks for both is an error at its
// key.
TEST(Cli, TheCommandLineOverridesAdaptiveAntialiasing) {
    std::string aa = write_file(
        "aa.yaml",
        "version: 1\nimage: {width: 8, height: 8}\ncamera: {position: [0, 0, 5], "
        "look_at: [0, 0, 0]}\nrender: {antialias: {threshold: 0.1, depth: 2}}\n"
        "lights: [{type: point, position: [2, 2, 5]}]\nobjects: [{type: sphere}]\n");
    std::string out;
    EXPECT_EQ(test::run(snell_cmd("render " + aa + " -o " + test::temp_dir() +
                                  "/aa.png --samples 4"),
                        &out),
              0);
    EXPECT_NE(out.find("note: --samples replaces the scene's render.antialias"),
              std::string::npos)
        << out;
    std::string both = write_file(
        "aa_both.yaml",
        "version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0]}\n"
        "render: {samples: 4, antialias: {depth: 2}}\nobjects: [{type: sphere}]\n");
    EXPECT_EQ(test::run(snell_cmd("render " + both + " -o " + test::temp_dir() +
                                  "/aa_both.png"),
                        &out),
              2);
    EXPECT_NE(out.find("aa_both.yaml:3:"), std::string::npos) << out;
    EXPECT_NE(out.find("needs samples: 1"), std::string::npos) << out;
}

// Group bounds under --stats: with no accelerator the AABBs cull (slide 46); under the
// BVH they reject nothing, since the BVH's boxes are the same boxes, and say so.
TEST(Cli, BoundingVolumeStatisticsExplainAabbsUnderAnAccelerator) {
    std::string scene = test::source_dir() + "/scenes/instances.yaml", out;
    std::string args = "render " + scene + " --width 48 --height 36 --stats -o " +
                       test::temp_dir() + "/inst.png";
    ASSERT_EQ(test::run(snell_cmd(args + " --accel none"), &out), 0) << out;
    size_t at = out.find("bounding volume aabb: ");
    ASSERT_NE(at, std::string::npos) << out;
    EXPECT_EQ(out.find(" 0 rejections", at), std::string::npos) << out;
    ASSERT_EQ(test::run(snell_cmd(args), &out), 0) << out;
    EXPECT_NE(out.find("0 rejections (0.0%) (the accelerator's boxes, which are these, "
                       "cull first)"),
              std::string::npos)
        << out;
}

TEST(Cli, ExposureAndToneCurveChangeOnlyThePng) {
    std::string scene = write_file("tm.yaml", kScene), dir = test::temp_dir(), out;
    ASSERT_EQ(
        test::run(snell_cmd("render " + scene + " -o " + dir + "/a.png --quiet"), &out),
        0);
    ASSERT_EQ(test::run(snell_cmd("render " + scene + " -o " + dir +
                                  "/b.png --exposure 2 --tonemap reinhard --quiet"),
                        &out),
              0);
    ASSERT_EQ(
        test::run(snell_cmd("render " + scene + " -o " + dir + "/a.exr --quiet"), &out),
        0);
    ASSERT_EQ(test::run(snell_cmd("render " + scene + " -o " + dir +
                                  "/b.exr --exposure 2 --quiet"),
                        &out),
              0);
    EXPECT_GT(
        test::max_difference(read_image(dir + "/a.png"), read_image(dir + "/b.png")),
        0.05);
    EXPECT_EQ(
        test::max_difference(read_image(dir + "/a.exr"), read_image(dir + "/b.exr")), 0);
    EXPECT_EQ(test::run(snell_cmd("render --tonemap aces"), &out), 2);
}

TEST(Cli, TheMemoryLimitIsCheckedBeforeAllocating) {
    std::string out;
    EXPECT_EQ(test::run(snell_cmd("render --width 8192 --height 8192 --memory-limit 100M "
                                  "-o never.png"),
                        &out),
              2);
    EXPECT_NE(out.find("8192x8192 pixels needs"), std::string::npos) << out;
    EXPECT_NE(out.find("memory limit of 100 MiB"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists("never.png"));
    EXPECT_EQ(test::run(snell_cmd("render --memory-limit lots"), &out), 2);
    EXPECT_NE(out.find("--memory-limit: cannot read 'lots'"), std::string::npos) << out;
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

const char* kPathScene = R"(version: 1
image: {width: 16, height: 12}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
render: {integrator: path, samples: 4}
lights: [{type: environment, color: 0.5}]
objects: [{type: sphere, material: {type: diffuse, reflectance: [0.2, 0.4, 0.6]}}]
)";

// --spectral on|off overrides render.spectral: the two transports give different images
// of a coloured scene (a product of spectra is not the product of their RGB), on is the
// scene's spectral: true, and an RGB-only integrator refuses on.
TEST(Cli, SpectralOnOrOffOverridesTheScene) {
    std::string scene = write_file("spec.yaml", kPathScene);
    std::string dir = test::temp_dir(), log;
    for (const char* mode : {"on", "off"})
        ASSERT_EQ(test::run(snell_cmd("render " + scene + " -o " + dir + "/spec-" + mode +
                                      ".exr --quiet --spectral " + mode),
                            &log),
                  0)
            << log;
    std::string text = kPathScene;
    text.replace(text.find("samples: 4"), 10, "samples: 4, spectral: true");
    std::string asked = write_file("spec2.yaml", text);
    ASSERT_EQ(
        test::run(snell_cmd("render " + asked + " -o " + dir + "/spec-yaml.exr --quiet"),
                  &log),
        0);
    Image on = read_image(dir + "/spec-on.exr"), off = read_image(dir + "/spec-off.exr");
    EXPECT_GT(test::max_difference(on, off), 1e-4);
    EXPECT_EQ(test::max_difference(on, read_image(dir + "/spec-yaml.exr")), 0.0);
    EXPECT_EQ(test::run(snell_cmd("render " + scene + " -o " + dir +
                                  "/w.exr --integrator whitted --spectral on"),
                        &log),
              2);
    EXPECT_NE(log.find("renders in RGB"), std::string::npos) << log;
}

TEST(Cli, ArbitraryOutputVariablesGoIntoTheExrOrBesideThePfm) {
    std::string scene = write_file("aov.yaml", kPathScene);
    std::string exr = test::temp_dir() + "/aov.exr", log;
    ASSERT_EQ(test::run(snell_cmd("render " + scene + " -o " + exr +
                                  " --aov albedo,normal,depth,variance --quiet"),
                        &log),
              0)
        << log;
    auto channels = exr_channels(exr);
    for (const char* c : {"R", "G", "B", "albedo.R", "albedo.G", "albedo.B", "normal.X",
                          "normal.Y", "normal.Z", "depth.Z", "variance.Y"})
        EXPECT_NE(std::find(channels.begin(), channels.end(), c), channels.end()) << c;
    // The sphere's centre: albedo its reflectance, normal toward the camera, depth 4.
    Image albedo = read_exr_layer(exr, "albedo", {"R", "G", "B"});
    Image normal = read_exr_layer(exr, "normal", {"X", "Y", "Z"});
    Image depth = read_exr_layer(exr, "depth", {"Z"});
    EXPECT_NEAR(albedo.at(8, 6).g, 0.4, 1e-6);
    EXPECT_NEAR(normal.at(8, 6).b, 1, 0.05);
    EXPECT_NEAR(depth.at(8, 6).r, 4, 0.05);
    // PFM: one file per layer beside the image.
    std::string pfm = test::temp_dir() + "/aov.pfm";
    ASSERT_EQ(
        test::run(snell_cmd("render " + scene + " -o " + pfm + " --aov depth --quiet"),
                  &log),
        0)
        << log;
    EXPECT_TRUE(fs::exists(test::temp_dir() + "/aov.depth.pfm"));
    // PNG cannot hold them; an unknown name is refused.
    EXPECT_EQ(test::run(snell_cmd("render " + scene + " -o x.png --aov depth"), &log), 2);
    EXPECT_EQ(test::run(snell_cmd("render " + scene + " -o x.exr --aov colour"), &log),
              2);
    EXPECT_NE(log.find("colour"), std::string::npos) << log;
}

TEST(Cli, ATimeLimitRendersWholePassesUntilItPasses) {
    std::string scene = write_file("timed.yaml", kPathScene);
    std::string out = test::temp_dir() + "/timed.exr", log;
    ASSERT_EQ(test::run(snell_cmd("render " + scene + " -o " + out +
                                  " --time-limit 0.3 --samples 100000 --stats"),
                        &log),
              0)
        << log;
    // Passes of 1, 2, 4, 8, 16, 16, ... samples: the count is a sum of them.
    auto at = log.find("samples: ");
    ASSERT_NE(at, std::string::npos) << log;
    long spp = std::stol(log.substr(at + 9));
    EXPECT_GT(spp, 0);
    EXPECT_LT(spp, 100000);
    EXPECT_TRUE(spp < 31 ? (spp & (spp + 1)) == 0 : (spp - 31) % 16 == 0) << spp;
    // The image is the one --samples gives for that count, bit for bit.
    std::string exact = test::temp_dir() + "/exact.exr";
    ASSERT_EQ(test::run(snell_cmd("render " + scene + " -o " + exact +
                                  " --quiet --samples " + std::to_string(spp)),
                        &log),
              0);
    EXPECT_EQ(test::max_difference(read_image(out), read_image(exact)), 0);
    // The chapter's jittered sampler cannot be split into passes: a clear refusal.
    std::string whitted = write_file("timed_whitted.yaml", kScene);
    EXPECT_EQ(
        test::run(snell_cmd("render " + whitted + " -o x.png --time-limit 1"), &log), 2);
    EXPECT_NE(log.find("jittered"), std::string::npos) << log;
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
