// The memory limit: sizes read as people write them, and checks that name the size.
#include "snell/util/memory_limit.h"

#include <gtest/gtest.h>

namespace snell {
namespace {

TEST(MemoryLimit, ReadsSizesWithUnits) {
    EXPECT_EQ(parse_memory_size("1000"), 1000u);
    EXPECT_EQ(parse_memory_size("512M"), 512ull << 20);
    EXPECT_EQ(parse_memory_size("4G"), 4ull << 30);
    EXPECT_EQ(parse_memory_size("4 GiB"), 4ull << 30);
    EXPECT_EQ(parse_memory_size("1.5gb"), 3ull << 29);
    EXPECT_EQ(parse_memory_size("2k"), 2048u);
    for (const char* bad : {"", "G", "4X", "-1G", "0", "1e3", "4G4", "1.2.3G"})
        EXPECT_FALSE(parse_memory_size(bad)) << bad;
}

TEST(MemoryLimit, ChecksNameTheSizeAndTheLimit) {
    uint64_t old = memory_limit();
    set_memory_limit(1ull << 30);
    EXPECT_EQ(over_memory_limit(1ull << 30, "x"), "");
    std::string m = over_memory_limit(3ull << 30, "the film");
    EXPECT_EQ(
        m, "the film needs 3 GiB, more than the memory limit of 1 GiB (--memory-limit)");
    EXPECT_THROW(check_memory(2ull << 30, "y"), InputError);
    EXPECT_NO_THROW(check_memory(1ull << 20, "y"));
    set_memory_limit(old);
    EXPECT_GT(default_memory_limit(), 1ull << 26);
}

}  // namespace
}  // namespace snell
