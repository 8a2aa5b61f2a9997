// snell-bench's ray files (RAYS.md): rays it writes, traced again from the file, give the
// same answers; a malformed file is an error.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <vector>

#include "test_util.h"

namespace snell {
namespace {

#ifdef SNELL_BENCH_BINARY
struct Record {
    float org[3], dir[3], tnear, tfar, t, u, v;
    uint32_t prim, occluded, source;
};
static_assert(sizeof(Record) == 56);

std::vector<Record> read_records(const std::string& path, uint64_t* n_primary) {
    std::ifstream in(path, std::ios::binary);
    char h[128];
    in.read(h, 128);
    EXPECT_EQ(std::memcmp(h, "RAYFILE1", 8), 0);
    uint64_t np, ns;
    std::memcpy(&np, h + 32, 8);
    std::memcpy(&ns, h + 40, 8);
    *n_primary = np;
    std::vector<Record> r(np + ns);
    in.read(reinterpret_cast<char*>(r.data()),
            std::streamsize(r.size() * sizeof(Record)));
    EXPECT_TRUE(in);
    return r;
}

TEST(Bench, RayFilesRoundTrip) {
    std::string dir = test::temp_dir(),
                mesh = test::source_dir() + "/scenes/assets/icosphere.ply";
    std::string made = dir + "/made.rays", traced = dir + "/traced.rays", log;
    ASSERT_EQ(test::run(std::string(SNELL_BENCH_BINARY) + " " + mesh +
                            " --size 32 --threads 1 --no-embree --write-rays " + made,
                        &log),
              0)
        << log;
    ASSERT_EQ(test::run(std::string(SNELL_BENCH_BINARY) + " " + mesh + " --rays " + made +
                            " --out " + traced + " --threads 1",
                        &log),
              0)
        << log;
    uint64_t np1, np2;
    auto a = read_records(made, &np1), b = read_records(traced, &np2);
    ASSERT_EQ(np1, 32u * 32u);
    ASSERT_EQ(a.size(), b.size());
    int hits = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].prim, b[i].prim) << i;
        EXPECT_EQ(a[i].t, b[i].t) << i;
        EXPECT_EQ(a[i].source, b[i].source);
        // Any-hit agrees with closest-hit over the whole ray.
        EXPECT_EQ(b[i].occluded, b[i].prim != 0xFFFFFFFFu ? 1u : 0u) << i;
        hits += b[i].prim != 0xFFFFFFFFu;
    }
    EXPECT_GT(hits, 100);
    std::ofstream(dir + "/bad.rays") << "NOTRAYS";
    EXPECT_EQ(test::run(std::string(SNELL_BENCH_BINARY) + " " + mesh + " --rays " + dir +
                            "/bad.rays --out " + dir + "/o.rays",
                        &log),
              2);
    EXPECT_NE(log.find("bad.rays"), std::string::npos) << log;
}
#endif

}  // namespace
}  // namespace snell
