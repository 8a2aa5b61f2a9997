// Distributed rendering: `mpirun -np 2` and `-np 3 --oversubscribe` on this machine
// give, byte for byte, the EXR of a single-process render (path tracing with AOVs, and
// the chapter's Whitted scene with adaptive antialiasing); --broadcast-scene gives the
// same. Skipped, saying so, where snell was built without MPI or mpirun is missing.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "test_util.h"

namespace snell {
namespace {

std::string bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// mpirun as CI runs it: as root, on more ranks than cores, in a container (no
// cross-memory attach), leak checks off (Open MPI's
// own allocations at exit are not snell's).
std::string mpirun(int ranks) {
    return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
           "OMPI_MCA_rmaps_base_oversubscribe=1 "
           "OMPI_MCA_btl_vader_single_copy_mechanism=none "
           "ASAN_OPTIONS=detect_leaks=0 "
           "mpirun --bind-to none -np " +
           std::to_string(ranks) + " ";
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
            ASSERT_EQ(test::run(mpirun(ranks) + snell + " render " + scene + " -o " +
                                    out + args + extra,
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
    ASSERT_EQ(test::run(mpirun(2) + snell + " render " + scene + " -o " + dir +
                            "/bd2.exr" + args,
                        &log),
              0)
        << log;
    EXPECT_TRUE(bytes_of(dir + "/bd2.exr") == one) << "the image differs";
}

TEST(Distributed, TheWhittedDemoWithAdaptiveAntialiasing) {
    if (!have_mpi()) GTEST_SKIP() << "snell was built without MPI, or mpirun is missing";
    std::string dir = test::temp_dir(), snell = SNELL_BINARY;
    std::string args = " --width 120 --height 90 --quiet";
    ASSERT_EQ(test::run(snell + " render -o " + dir + "/demo1.png" + args), 0);
    std::string log;
    ASSERT_EQ(
        test::run(mpirun(3) + snell + " render -o " + dir + "/demo3.png" + args, &log), 0)
        << log;
    EXPECT_TRUE(bytes_of(dir + "/demo3.png") == bytes_of(dir + "/demo1.png"));
}

TEST(Distributed, PassesAreRefusedWithAReason) {
    if (!have_mpi()) GTEST_SKIP() << "snell was built without MPI, or mpirun is missing";
    std::string dir = test::temp_dir(), snell = SNELL_BINARY, log;
    int status = test::run(mpirun(2) + snell + " render " + test::source_dir() +
                               "/scenes/cornell.yaml --width 16 --height 16 -o " + dir +
                               "/t.exr --time-limit 1",
                           &log);
    EXPECT_NE(status, 0);
    EXPECT_NE(log.find("do not work across MPI processes yet"), std::string::npos) << log;
}

}  // namespace
}  // namespace snell
