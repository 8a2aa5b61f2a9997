#include "snell/io/vol_reader.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

namespace snell {

namespace {

template <class T>
T little_endian(const char* p) {
    uint32_t u;
    std::memcpy(&u, p, 4);
    if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
    return std::bit_cast<T>(u);
}

template <class T>
void put_little_endian(std::string* out, T v) {
    uint32_t u = std::bit_cast<uint32_t>(v);
    if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
    char b[4];
    std::memcpy(b, &u, 4);
    out->append(b, 4);
}

constexpr size_t kHeader = 48;

}  // namespace

std::string read_mitsuba_vol(const std::string& path, uint64_t max_voxels,
                             DensityGrid* out) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return "cannot read it";
    char h[kHeader];
    in.read(h, kHeader);
    if (in.gcount() < 4 || std::memcmp(h, "VOL", 3) != 0)
        return "not a Mitsuba volume file (it must begin with \"VOL\")";
    if (h[3] != 3)
        return "version " + std::to_string(int(static_cast<unsigned char>(h[3]))) +
               " (snell reads version 3)";
    if (static_cast<size_t>(in.gcount()) < kHeader) return "its header is cut short";
    const int32_t encoding = little_endian<int32_t>(h + 4);
    if (encoding != 1)
        return "encoding " + std::to_string(encoding) + " (snell reads 1, float32)";
    int32_t n[3];
    for (int a = 0; a < 3; ++a) {
        n[a] = little_endian<int32_t>(h + 8 + 4 * a);
        if (n[a] < 1 || n[a] > 4096)
            return "a resolution of " + std::to_string(n[a]) +
                   " voxels along an axis (snell reads 1 to 4096)";
    }
    const int32_t channels = little_endian<int32_t>(h + 20);
    if (channels != 1)
        return std::to_string(channels) +
               " channels (a density grid has 1; snell reads one-channel volumes)";
    float box[6];
    for (int k = 0; k < 6; ++k) {
        box[k] = little_endian<float>(h + 24 + 4 * k);
        if (!std::isfinite(box[k])) return "its bounding box is not finite";
    }
    for (int a = 0; a < 3; ++a)
        if (!(box[a] < box[a + 3]))
            return "its bounding box is empty (each max must be above its min)";
    const uint64_t count = uint64_t(n[0]) * n[1] * n[2];
    if (count > max_voxels)
        return "its " + std::to_string(count) +
               " voxels are more than the memory limit allows";
    // The file's length first, so a header that promises more than it holds allocates
    // nothing.
    in.seekg(0, std::ios::end);
    const uint64_t length = static_cast<uint64_t>(in.tellg());
    if (length < kHeader + count * 4)
        return "it holds fewer than the " + std::to_string(count) +
               " values its header gives";
    in.seekg(kHeader);
    out->nx = n[0], out->ny = n[1], out->nz = n[2];
    out->box = Bounds3(Point3(box[0], box[1], box[2]), Point3(box[3], box[4], box[5]));
    out->layout = DensityGrid::Layout::kVoxels;
    out->values.resize(count);
    in.read(reinterpret_cast<char*>(out->values.data()),
            static_cast<std::streamsize>(count * 4));
    if (static_cast<uint64_t>(in.gcount()) != count * 4) return "cannot read its values";
    for (uint64_t i = 0; i < count; ++i) {
        float& v = out->values[i];
        if constexpr (std::endian::native == std::endian::big)
            v = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<uint32_t>(v)));
        if (!(v >= 0) || !std::isfinite(v))
            return "value " + std::to_string(i) + " is negative or not finite";
    }
    out->max_value = *std::max_element(out->values.begin(), out->values.end());
    return "";
}

std::string write_mitsuba_vol(const std::string& path, const DensityGrid& g) {
    std::string bytes = "VOL";
    bytes.push_back(3);
    put_little_endian(&bytes, int32_t(1));
    for (int v : {g.nx, g.ny, g.nz, 1}) put_little_endian(&bytes, int32_t(v));
    for (const Point3& p : {g.box.lo, g.box.hi})
        for (int a = 0; a < 3; ++a) put_little_endian(&bytes, float(p[a]));
    for (float v : g.values) put_little_endian(&bytes, v);
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return f ? "" : "cannot write '" + path + "'";
}

}  // namespace snell
