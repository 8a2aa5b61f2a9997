// Animations: `--frames A..B` renders frame f as the scene at time f * frame_time (the
// shutter, keyframed motion and the camera path all move on by that much), each frame to
// its own file; checked bit for bit against single renders of the equivalent static
// scene, and under MPI against the single-process frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "snell/image/image_io.h"
#include "test_util.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

std::string write_file(const std::string& name, const std::string& text) {
    std::string path = test::temp_dir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

std::string bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// A ball rolling from x = -1 at time 0 to x = 1 at time 2, seen with motion blur over
// a quarter of a time unit (SHUTTER is replaced), by a camera given by CAMERA.
std::string scene_text(const std::string& shutter, const std::string& camera) {
    return R"(version: 1
image: {width: 32, height: 24}
camera:
  position: [0, 1, 4]
  look_at: [0, 0.5, 0]
  fov: 50
  shutter: )" +
           shutter + "\n" + camera + R"(
render: {integrator: distributed, samples: 4, frame_time: 0.5}
lights: [{type: point, position: [3, 6, 8], intensity: 20}]
objects:
  - {type: plane, material: {type: diffuse, reflectance: {type: checker, a: 0.8, b: 0.2}}}
  - type: sphere
    radius: 0.5
    material: {type: diffuse, reflectance: [0.8, 0.3, 0.2]}
    keyframes:
      - {time: 0, transform: [{translate: [-1, 0.5, 0]}]}
      - {time: 2, transform: [{translate: [1, 0.5, 0]}]}
)";
}

const std::string kSnell = SNELL_BINARY;

TEST(Animation, FramesGoToNumberedFiles) {
    std::string dir = test::temp_dir() + "/frames";
    fs::create_directories(dir);
    std::string scene = write_file("anim_files.yaml", scene_text("[0, 0.25]", ""));
    ASSERT_EQ(test::run(kSnell + " render " + scene + " --frames 0..2 --quiet -o " + dir +
                        "/shot.pfm"),
              0);
    for (const char* name : {"shot.0000.pfm", "shot.0001.pfm", "shot.0002.pfm"})
        EXPECT_TRUE(fs::exists(dir + "/" + name)) << name;
    EXPECT_FALSE(fs::exists(dir + "/shot.pfm"));
    EXPECT_FALSE(fs::exists(dir + "/shot.0003.pfm"));
    // The frames differ: the ball moves.
    EXPECT_NE(bytes_of(dir + "/shot.0000.pfm"), bytes_of(dir + "/shot.0002.pfm"));
    ASSERT_EQ(test::run(kSnell + " render " + scene + " --frames 7 --quiet -o " + dir +
                        "/take.###.pfm"),
              0);
    EXPECT_TRUE(fs::exists(dir + "/take.007.pfm"));
}

TEST(Animation, FrameFIsTheSceneAtTimeFTimesTheFrameTime) {
    std::string dir = test::temp_dir();
    std::string anim = write_file("anim_shift.yaml", scene_text("[0, 0.25]", ""));
    // Frame 3 at frame_time 0.5 opens the shutter at 1.5.
    std::string still = write_file("still_shift.yaml", scene_text("[1.5, 1.75]", ""));
    ASSERT_EQ(test::run(kSnell + " render " + anim + " --frames 3 --quiet -o " + dir +
                        "/f.####.pfm"),
              0);
    ASSERT_EQ(test::run(kSnell + " render " + still + " --quiet -o " + dir + "/s.pfm"),
              0);
    std::string frame = bytes_of(dir + "/f.0003.pfm");
    ASSERT_FALSE(frame.empty());
    EXPECT_TRUE(frame == bytes_of(dir + "/s.pfm")) << "frame 3 is not the scene at 1.5";
    // --frame-time overrides the scene's: frame 1 at 1.5 is the same image.
    ASSERT_EQ(test::run(kSnell + " render " + anim +
                        " --frames 1 --frame-time 1.5 --quiet -o " + dir + "/g.pfm"),
              0);
    EXPECT_TRUE(bytes_of(dir + "/g.0001.pfm") == frame);
    // Frame 0 is the plain render.
    ASSERT_EQ(test::run(kSnell + " render " + anim + " --frames 0 --quiet -o " + dir +
                        "/h.pfm"),
              0);
    ASSERT_EQ(test::run(kSnell + " render " + anim + " --quiet -o " + dir + "/plain.pfm"),
              0);
    EXPECT_TRUE(bytes_of(dir + "/h.0000.pfm") == bytes_of(dir + "/plain.pfm"));
}

TEST(Animation, TheCameraFollowsItsPath) {
    std::string dir = test::temp_dir();
    // Keys at times 1 and 2: frame 3 (time 1.5) halfway, frames 0 and 6 held at the ends.
    std::string path = R"(  keyframes:
    - {time: 1, position: [0, 1, 4]}
    - {time: 2, position: [2, 1.5, 4], fov: 40})";
    std::string anim = write_file("anim_cam.yaml", scene_text("[0, 0]", path));
    ASSERT_EQ(test::run(kSnell + " render " + anim + " --frames 0..6 --quiet -o " + dir +
                        "/c.pfm"),
              0);
    // A still of the camera at `position` with `fov`, and the ball at time t (the
    // shutter [t, t] by hand).
    auto at = [&](const std::string& name, const char* position, const char* fov,
                  const char* t) {
        std::string text = scene_text(std::string("[") + t + ", " + t + "]", "");
        text.replace(text.find("[0, 1, 4]"), 9, position);
        text.replace(text.find("fov: 50"), 7, std::string("fov: ") + fov);
        std::string file = write_file(name + ".yaml", text);
        EXPECT_EQ(test::run(kSnell + " render " + file + " --quiet -o " + dir + "/" +
                            name + ".pfm"),
                  0);
        return bytes_of(dir + "/" + name + ".pfm");
    };
    EXPECT_TRUE(bytes_of(dir + "/c.0000.pfm") == at("cam0", "[0, 1, 4]", "50", "0"));
    EXPECT_TRUE(bytes_of(dir + "/c.0003.pfm") == at("cam3", "[1, 1.25, 4]", "45", "1.5"));
    EXPECT_TRUE(bytes_of(dir + "/c.0006.pfm") == at("cam6", "[2, 1.5, 4]", "40", "3"));
    EXPECT_FALSE(bytes_of(dir + "/c.0003.pfm") == bytes_of(dir + "/c.0000.pfm"));
}

TEST(Animation, BadAnimationsAreClearErrors) {
    std::string dir = test::temp_dir(), out;
    std::string scene = write_file("anim_bad.yaml", scene_text("[0, 0.25]", ""));
    EXPECT_EQ(
        test::run(kSnell + " render " + scene + " --frames 4..2 -o " + dir + "/x.pfm",
                  &out),
        2);
    EXPECT_NE(out.find("--frames: expected FIRST..LAST"), std::string::npos) << out;
    EXPECT_EQ(
        test::run(kSnell + " render " + scene + " --frames a..b -o " + dir + "/x.pfm",
                  &out),
        2);
    EXPECT_EQ(test::run(kSnell + " render " + scene +
                            " --frames 0..1 --time-limit 1 -o " + dir + "/x.pfm",
                        &out),
              2);
    EXPECT_NE(out.find("--frames renders whole frames"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir + "/x.0000.pfm"));
    // Keyframe times must increase, and each key must be a camera.
    std::string back = write_file("anim_back.yaml", scene_text("[0, 0]", R"(  keyframes:
    - {time: 1, position: [0, 1, 4]}
    - {time: 1, position: [2, 1, 4]})"));
    EXPECT_EQ(test::run(kSnell + " render " + back + " -o " + dir + "/x.pfm", &out), 2);
    EXPECT_NE(out.find("anim_back.yaml:10:7: error: camera.keyframes: the times must "
                       "increase"),
              std::string::npos)
        << out;
    std::string blind = write_file("anim_blind.yaml", scene_text("[0, 0]", R"(  keyframes:
    - {time: 1, position: [0, 0.5, 0]})"));
    EXPECT_EQ(test::run(kSnell + " render " + blind + " -o " + dir + "/x.pfm", &out), 2);
    EXPECT_NE(out.find("anim_blind.yaml:9:7: error: camera keyframe: look_at equals "
                       "position"),
              std::string::npos)
        << out;
    // A path through look_at: valid keys, a degenerate camera at time 1 (frame 2).
    std::string through =
        write_file("anim_through.yaml", scene_text("[0, 0]", R"(  keyframes:
    - {time: 0, position: [0, 0.5, -2]}
    - {time: 2, position: [0, 0.5, 2]})"));
    EXPECT_EQ(
        test::run(kSnell + " render " + through + " --frames 0..3 -o " + dir + "/t.pfm",
                  &out),
        2);
    EXPECT_NE(out.find("frame 2 (time 1"), std::string::npos) << out;
    EXPECT_TRUE(fs::exists(dir + "/t.0001.pfm"));  // the frames before it are kept
    EXPECT_FALSE(fs::exists(dir + "/t.0002.pfm"));
    // The same path opening its shutter at time 1 in a plain render.
    std::string at1 =
        write_file("anim_through1.yaml", scene_text("[1, 1]", R"(  keyframes:
    - {time: 0, position: [0, 0.5, -2]}
    - {time: 2, position: [0, 0.5, 2]})"));
    EXPECT_EQ(test::run(kSnell + " render " + at1 + " -o " + dir + "/u.pfm", &out), 2);
    EXPECT_NE(out.find("the camera path at time 1"), std::string::npos) << out;
}

TEST(Animation, FramesUnderMpiAreTheSingleProcessFrames) {
#ifndef SNELL_HAVE_MPI
    GTEST_SKIP() << "snell was built without MPI";
#else
    if (test::run("command -v mpirun >/dev/null") != 0) GTEST_SKIP() << "no mpirun";
    std::string dir = test::temp_dir();
    std::string scene = write_file("anim_mpi.yaml", scene_text("[0, 0.25]", ""));
    ASSERT_EQ(test::run(kSnell + " render " + scene + " --frames 1..2 --quiet -o " + dir +
                        "/one.exr"),
              0);
    std::string log;
    ASSERT_EQ(test::run(test::mpirun(2) + kSnell + " render " + scene +
                            " --frames 1..2 --quiet -o " + dir + "/two.exr",
                        &log),
              0)
        << log;
    for (const char* f : {"0001", "0002"}) {
        std::string one = bytes_of(dir + "/one." + f + ".exr");
        ASSERT_FALSE(one.empty());
        EXPECT_TRUE(bytes_of(dir + "/two." + f + ".exr") == one) << "frame " << f;
    }
    // Frames from one queue: three ranks, five frames of a moving camera and ball,
    // path traced; every frame is its single-process self.
    std::string path = R"(  keyframes:
    - {time: 0, position: [0, 1, 4]}
    - {time: 2, position: [2, 1.5, 4], fov: 40})";
    std::string text = scene_text("[0, 0.25]", path);
    text.replace(text.find("integrator: distributed"), 23, "integrator: path");
    std::string moving = write_file("anim_mpi_path.yaml", text);
    ASSERT_EQ(test::run(kSnell + " render " + moving + " --frames 0..4 --quiet -o " +
                        dir + "/p1.exr"),
              0);
    ASSERT_EQ(test::run(test::mpirun(3) + kSnell + " render " + moving +
                            " --frames 0..4 --quiet -o " + dir + "/p3.exr",
                        &log),
              0)
        << log;
    for (const char* f : {"0000", "0001", "0002", "0003", "0004"}) {
        std::string one = bytes_of(dir + "/p1." + f + ".exr");
        ASSERT_FALSE(one.empty());
        EXPECT_TRUE(bytes_of(dir + "/p3." + f + ".exr") == one) << "frame " << f;
    }
    EXPECT_FALSE(bytes_of(dir + "/p1.0000.exr") == bytes_of(dir + "/p1.0004.exr"));
#endif
}

}  // namespace
}  // namespace snell
