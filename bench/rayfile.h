// Ray files of RAYS.md: a 128-byte header, then 56-byte records, little-endian.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace snell::bench {

struct RayRecord {
    float org[3], dir[3];
    float tnear, tfar;
    float t, u, v;
    uint32_t prim, occluded, source;
};
static_assert(sizeof(RayRecord) == 56);

struct RayFile {
    uint32_t width = 0, height = 0, num_triangles = 0;
    uint64_t n_primary = 0, n_secondary = 0;
    std::vector<RayRecord> rays;
};

// Throw std::runtime_error with the file's name on any problem.
RayFile read_ray_file(const std::string& path);
void write_ray_file(const std::string& path, const RayFile& file);

}  // namespace snell::bench
