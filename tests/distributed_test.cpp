// Distributed rendering: `mpirun -np 2` and `-np 3 --oversubscribe` on this machine
// give, byte for byte, the EXR of a single-process render (path tracing with AOVs, and
// the chapter's Whitted scene with adaptive antialiasing); --broadcast-scene gives the
// same. Skipped, saying so, where snell was built without MPI or mpirun is missing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include "snell/render/checkpoint.h"
#include "test_util.h"

namespace snell {
namespace {

std::string bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

bool have_mpi() {
#ifdef SNELL_HAVE_MPI
    return test::run("command -v mpirun >/dev/null") == 0;
#else
    return false;
#endif
}

TEST(Distributed, EveryRankCountGivesTheSingleProcessImage) {
    if (!have_mpi()) GTEST_SKIP() << "snell was built without MPI, or mpirun is missing";
    std::string dir = test::temp_dir(), snell = SNELL_BINARY;
    std::string scene = test::source_dir() + "/scenes/cornell.yaml";
    std::string args = " --width 72 --height 56 --samples 8 --aov depth,variance --quiet";
    ASSERT_EQ(test::run(snell + " render " + scene + " -o " + dir + "/one.exr" + args),
              0);
    std::string one = bytes_of(dir + "/one.exr");
    ASSERT_FALSE(one.empty());
    for (int ranks : {2, 3}) {
        for (const char* extra : {"", " --broadcast-scene"}) {
            SCOPED_TRACE(std::to_string(ranks) + " ranks" + extra);
            std::string out = dir + "/mpi.exr", log;
            std::remove(out.c_str());
            ASSERT_EQ(test::run(test::mpirun(ranks) + snell + " render " + scene +
                                    " -o " + out + args + extra,
                                &log),
                      0)
                << log;
            EXPECT_TRUE(bytes_of(out) == one) << "the image differs";
        }
    }
}

TEST(Distributed, BidirectionalSplatsFromEveryRankGiveTheSingleProcessImage) {
    if (!have_mpi()) GTEST_SKIP() << "snell was built without MPI, or mpirun is missing";
    std::string dir = test::temp_dir(), snell = SNELL_BINARY;
    std::string scene = test::source_dir() + "/scenes/caustics.yaml";
    std::string args = " --width 48 --height 30 --samples 4 --quiet";
    ASSERT_EQ(test::run(snell + " render " + scene + " -o " + dir + "/bd1.exr" + args),
              0);
    std::string one = bytes_of(dir + "/bd1.exr"), log;
    ASSERT_FALSE(one.empty());
    // Three ranks too: a rank that finishes first sends its splats while rank 0 may
    // still serve the others (its serving loop once took them for a stray message and
    // ended the job; whether a run meets that moment depends on the timing).
    for (int ranks : {2, 3}) {
        SCOPED_TRACE(std::to_string(ranks) + " ranks");
        std::string out = dir + "/bd" + std::to_string(ranks) + "r.exr";
        ASSERT_EQ(test::run(test::mpirun(ranks) + snell + " render " + scene + " -o " +
                                out + args,
                            &log),
                  0)
            << log;
        EXPECT_TRUE(bytes_of(out) == one) << "the image differs";
    }
}

TEST(Distributed, TheWhittedDemoWithAdaptiveAntialiasing) {
    if (!have_mpi()) GTEST_SKIP() << "snell was built without MPI, or mpirun is missing";
    std::string dir = test::temp_dir(), snell = SNELL_BINARY;
    std::string args = " --width 120 --height 90 --quiet";
    ASSERT_EQ(test::run(snell + " render -o " + dir + "/demo1.png" + args), 0);
    std::string log;
    ASSERT_EQ(
        test::run(test::mpirun(3) + snell + " render -o " + dir + "/demo3.png" + args,
                  &log),
        0)
        << log;
    EXPECT_TRUE(bytes_of(dir + "/demo3.png") == bytes_of(dir + "/demo1.png"));
}

// Checkpoints and resuming cross the process count both ways: a job's checkpoint
// resumes in one process, one process's in a job, and either ends at the EXR of one
// uninterrupted single-process render; a time limit stops a job after a whole pass.
TEST(Distributed, CheckpointsAndResumingGiveTheSingleProcessImage) {
    if (!have_mpi()) GTEST_SKIP() << "snell was built without MPI, or mpirun is missing";
    std::string dir = test::temp_dir(), snell = SNELL_BINARY, log;
    std::string render = snell + " render " + test::source_dir() + "/scenes/cornell.yaml";
    std::string args = " --width 56 --height 40 --aov depth --quiet";
    ASSERT_EQ(test::run(render + " -o " + dir + "/one.exr --samples 12" + args), 0);
    std::string one = bytes_of(dir + "/one.exr");
    ASSERT_FALSE(one.empty());
    // A job that checkpoints as it goes gives the same image.
    ASSERT_EQ(
        test::run(test::mpirun(2) + render + " -o " + dir + "/a.exr --samples 12" + args +
                      " --checkpoint " + dir + "/a.ckpt --checkpoint-every 0",
                  &log),
        0)
        << log;
    EXPECT_TRUE(bytes_of(dir + "/a.exr") == one);
    // A job's checkpoint (7 of 12), resumed in one process.
    ASSERT_EQ(test::run(test::mpirun(2) + render + " -o " + dir + "/b.exr --samples 7" +
                            args + " --checkpoint " + dir + "/b.ckpt",
                        &log),
              0)
        << log;
    EXPECT_EQ(read_checkpoint(dir + "/b.ckpt").state.next_sample, 7u);
    ASSERT_EQ(test::run(render + " -o " + dir + "/b.exr --samples 12" + args +
                            " --resume " + dir + "/b.ckpt",
                        &log),
              0)
        << log;
    EXPECT_TRUE(bytes_of(dir + "/b.exr") == one);
    // One process's checkpoint (3 of 12), resumed by three.
    ASSERT_EQ(test::run(render + " -o " + dir + "/c.exr --samples 3" + args +
                            " --checkpoint " + dir + "/c.ckpt",
                        &log),
              0)
        << log;
    ASSERT_EQ(test::run(test::mpirun(3) + render + " -o " + dir + "/c.exr --samples 12" +
                            args + " --resume " + dir + "/c.ckpt",
                        &log),
              0)
        << log;
    EXPECT_TRUE(bytes_of(dir + "/c.exr") == one);
    // A time limit: every tile gets the same samples (whole passes).
    ASSERT_EQ(test::run(test::mpirun(2) + render + " -o " + dir + "/d.exr" + args +
                            " --time-limit 0.3 --checkpoint " + dir + "/d.ckpt",
                        &log),
              0)
        << log;
    Checkpoint d = read_checkpoint(dir + "/d.ckpt");
    EXPECT_TRUE(d.state.tile_next.empty());
    EXPECT_GT(d.state.next_sample, 0u);
    EXPECT_EQ(d.film.sample_count(0, 0), d.film.sample_count(55, 39));
}

// A rank killed in the middle of a job loses nothing rank 0 has checkpointed: the job
// ends, and resuming its checkpoint in one process gives the uninterrupted image.
TEST(Distributed, AKilledRankLosesNoCheckpointedWork) {
    if (!have_mpi()) GTEST_SKIP() << "snell was built without MPI, or mpirun is missing";
    std::string dir = test::temp_dir(), snell = SNELL_BINARY, log;
    std::string render = snell + " render " + test::source_dir() + "/scenes/cornell.yaml";
    std::string args = " --width 48 --height 32 --samples 256 --quiet";
    ASSERT_EQ(test::run(render + " -o " + dir + "/one.exr" + args), 0);
    // Start the job, wait for its first checkpoint, kill one of mpirun's children.
    std::string ckpt = dir + "/k.ckpt";
    std::string script =
        test::mpirun(2) + render + " -o " + dir + "/k.exr" + args + " --checkpoint " +
        ckpt +
        " --checkpoint-every 0 & job=$!; "
        "i=0; while [ ! -f " +
        ckpt +
        " ] && [ $i -lt 3000 ]; do sleep 0.01; i=$((i+1)); done; "
        "kid=; for f in /proc/[0-9]*/stat; do read -r p c s pp rest < $f 2>/dev/null "
        "&& [ \"$pp\" = \"$job\" ] && kid=$p; done; "
        "[ -n \"$kid\" ] && kill -9 $kid; wait $job; echo job ended $?";
    test::run("sh -c '" + script + "' 2>&1", &log);
    ASSERT_TRUE(std::filesystem::exists(ckpt)) << log;
    Checkpoint k = read_checkpoint(ckpt);
    std::cerr << "[ info     ] the job's last checkpoint holds " << k.film.total_samples()
              << " of " << 48 * 32 * 256 << " pixel-samples"
              << (k.state.tile_next.empty() ? "" : ", tiles unequal") << "\n";
    ASSERT_EQ(
        test::run(render + " -o " + dir + "/r.exr" + args + " --resume " + ckpt, &log), 0)
        << log;
    EXPECT_TRUE(bytes_of(dir + "/r.exr") == bytes_of(dir + "/one.exr"));
}

// What a distributed render cannot split is refused with a reason.
TEST(Distributed, BidirectionalPassesAreRefusedWithAReason) {
    if (!have_mpi()) GTEST_SKIP() << "snell was built without MPI, or mpirun is missing";
    std::string dir = test::temp_dir(), snell = SNELL_BINARY, log;
    int status = test::run(test::mpirun(2) + snell + " render " + test::source_dir() +
                               "/scenes/caustics.yaml --width 16 --height 16 -o " + dir +
                               "/t.exr --time-limit 1",
                           &log);
    EXPECT_EQ(status, 2);
    EXPECT_NE(log.find("a distributed 'bdpt' render takes neither"), std::string::npos)
        << log;
}

}  // namespace
}  // namespace snell
