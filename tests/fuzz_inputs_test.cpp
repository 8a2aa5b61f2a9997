// Every committed fuzzing seed and regression input (fuzz/seeds, fuzz/regressions),
// through the same targets libFuzzer drives: each must end in a result or an input
// error, never a crash, a sanitizer report or another exception. This runs in every
// build, with or without clang, so the regressions stay fixed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "targets.h"
#include "test_util.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

std::vector<uint8_t> bytes_of(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(FuzzInputs, EverySeedAndRegressionIsHandled) {
    size_t inputs = 0;
    for (const auto& target : fuzz::targets()) {
        for (const char* kind : {"seeds", "regressions"}) {
            fs::path dir = fs::path(test::source_dir()) / "fuzz" / kind / target.name;
            ASSERT_TRUE(fs::is_directory(dir)) << dir;
            for (const auto& e : fs::directory_iterator(dir)) {
                SCOPED_TRACE(e.path().string());
                std::vector<uint8_t> data = bytes_of(e.path());
                EXPECT_NO_THROW(target.run(data.data(), data.size()));
                ++inputs;
            }
        }
    }
    EXPECT_GE(inputs, 25u);
}

TEST(FuzzInputs, TargetsAreFoundByName) {
    for (const char* name : {"scene", "ply", "obj", "bpt", "image"})
        EXPECT_NE(fuzz::find_target(name), nullptr) << name;
    EXPECT_EQ(fuzz::find_target("nothing"), nullptr);
}

// Every target is built (fuzz/CMakeLists.txt's list) and run by CI's fuzz step
// (fuzz/run.sh's default list) or named in its list of targets run by hand (with its
// reason there): a target missing from both would go unfuzzed, or fail CI's build.
TEST(FuzzInputs, EveryTargetIsBuiltAndRun) {
    auto text = [](const char* file) {
        std::ifstream f(fs::path(test::source_dir()) / "fuzz" / file);
        return std::string(std::istreambuf_iterator<char>(f),
                           std::istreambuf_iterator<char>());
    };
    std::string cmake = text("CMakeLists.txt"), run = text("run.sh");
    auto line_with = [](const std::string& s, const std::string& start) {
        size_t at = s.find(start);
        return at == std::string::npos ? std::string()
                                       : s.substr(at, s.find('\n', at) - at);
    };
    // The lists as words: parentheses become spaces.
    auto words = [](std::string s) {
        for (char& c : s)
            if (c == '(' || c == ')') c = ' ';
        return s + " ";
    };
    std::string built = words(line_with(cmake, "foreach(target ")),
                ran = words(line_with(run, "|| targets=(")) +
                      words(line_with(run, "manual_targets=("));
    ASSERT_GT(built.size(), 1u);
    ASSERT_GT(ran.size(), 1u);
    for (const auto& target : fuzz::targets()) {
        std::string name = std::string(" ") + target.name + " ";
        EXPECT_NE(built.find(name), std::string::npos)
            << target.name << " not in " << built;
        EXPECT_NE(ran.find(name), std::string::npos) << target.name << " not in " << ran;
    }
}

}  // namespace
}  // namespace snell
