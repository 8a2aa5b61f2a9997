#include "rayfile.h"

#include <bit>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace snell::bench {

static_assert(std::endian::native == std::endian::little, "ray files are little-endian");

RayFile read_ray_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open the ray file");
    char h[128];
    if (!in.read(h, 128))
        throw std::runtime_error(path + ": shorter than its 128-byte header");
    if (std::memcmp(h, "RAYFILE1", 8) != 0)
        throw std::runtime_error(path + ": not a ray file (magic)");
    uint32_t version, header_size, record_size;
    std::memcpy(&version, h + 8, 4);
    std::memcpy(&header_size, h + 12, 4);
    std::memcpy(&record_size, h + 16, 4);
    if (version != 1 || header_size != 128 || record_size != 56)
        throw std::runtime_error(path + ": unsupported version or sizes");
    RayFile f;
    std::memcpy(&f.width, h + 20, 4);
    std::memcpy(&f.height, h + 24, 4);
    std::memcpy(&f.num_triangles, h + 28, 4);
    std::memcpy(&f.n_primary, h + 32, 8);
    std::memcpy(&f.n_secondary, h + 40, 8);
    uint64_t n = f.n_primary + f.n_secondary;
    if (n > (uint64_t(1) << 31)) throw std::runtime_error(path + ": too many rays");
    f.rays.resize(n);
    if (!in.read(reinterpret_cast<char*>(f.rays.data()), std::streamsize(n * 56)))
        throw std::runtime_error(path + ": fewer records than the header says");
    return f;
}

void write_ray_file(const std::string& path, const RayFile& f) {
    std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary);
        char h[128] = {};
        std::memcpy(h, "RAYFILE1", 8);
        uint32_t version = 1, header_size = 128, record_size = 56;
        std::memcpy(h + 8, &version, 4);
        std::memcpy(h + 12, &header_size, 4);
        std::memcpy(h + 16, &record_size, 4);
        std::memcpy(h + 20, &f.width, 4);
        std::memcpy(h + 24, &f.height, 4);
        std::memcpy(h + 28, &f.num_triangles, 4);
        std::memcpy(h + 32, &f.n_primary, 8);
        std::memcpy(h + 40, &f.n_secondary, 8);
        std::memcpy(h + 48, "snell-bench", 11);
        out.write(h, 128);
        out.write(reinterpret_cast<const char*>(f.rays.data()),
                  std::streamsize(f.rays.size() * 56));
        if (!out) throw std::runtime_error(path + ": cannot write");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
        throw std::runtime_error(path + ": cannot rename");
}

}  // namespace snell::bench
