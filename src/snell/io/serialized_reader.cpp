// Mitsuba's serialized mesh format (versions 3 and 4). Each mesh: uint16 0x041C, uint16
// version, then a zlib stream of: uint32 flags (0x1 normals, 0x2 uvs, 0x8 colours,
// 0x2000 doubles), in version 4 the name ending in a zero byte, uint64 vertex and
// triangle counts, then the arrays (positions, normals, uvs, colours) and the uint32
// indices. The file ends with the meshes' offsets (uint64 in version 4, uint32 in 3)
// and their uint32 count. Everything little-endian.
#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "snell/io/compressed.h"
#include "snell/io/mesh_io.h"
#include "snell/util/memory_limit.h"

namespace snell {

namespace {

constexpr uint16_t kMagic = 0x041C;

template <class T>
T load_le(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    if constexpr (std::endian::native == std::endian::big) {
        char b[sizeof v];
        std::memcpy(b, &v, sizeof v);
        std::reverse(b, b + sizeof v);
        std::memcpy(&v, b, sizeof v);
    }
    return v;
}

// Reads values out of the decompressed mesh, failing with the file's name at its end.
struct Cursor {
    const std::string& data;
    size_t at = 0;
    const std::string& name;
    void need(uint64_t n) const {
        if (n > data.size() - at)
            throw MeshError(name + ": error: the serialized mesh ends early");
    }
    template <class T>
    T get() {
        need(sizeof(T));
        T v = load_le<T>(data.data() + at);
        at += sizeof(T);
        return v;
    }
    double real(bool dbl) { return dbl ? get<double>() : double(get<float>()); }
};

}  // namespace

MeshData read_serialized(const std::string& path, const std::string& name, int index,
                         bool face_normals) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw MeshError(name +
                        ": error: cannot open the mesh file: " + std::strerror(errno));
    std::string file((std::istreambuf_iterator<char>(in)),
                     std::istreambuf_iterator<char>());
    auto fail = [&](const std::string& msg) {
        throw MeshError(name + ": error: " + msg);
    };
    if (file.size() < 4 || load_le<uint16_t>(file.data()) != kMagic)
        fail("not a Mitsuba serialized mesh (no 0x041C header)");
    uint16_t version = load_le<uint16_t>(file.data() + 2);
    if (version != 3 && version != 4)
        fail("serialized version " + std::to_string(version) +
             " is not read (versions 3 and 4 are)");
    size_t offset = 0;
    if (index != 0) {
        // The table of offsets at the end of the file.
        if (file.size() < 8) fail("no table of meshes at the end of the file");
        uint32_t count = load_le<uint32_t>(file.data() + file.size() - 4);
        if (index < 0 || uint32_t(index) >= count)
            fail("shape_index " + std::to_string(index) +
                 " is out of range (the file has " + std::to_string(count) + " meshes)");
        size_t width = version == 4 ? 8 : 4;
        if (uint64_t(count) * width + 4 > file.size()) fail("a damaged table of meshes");
        size_t slot = file.size() - 4 - width * (count - index);
        offset = version == 4 ? size_t(load_le<uint64_t>(file.data() + slot))
                              : size_t(load_le<uint32_t>(file.data() + slot));
        // (Compared without adding to the offset, which may be any 64-bit number.)
        if (offset > file.size() || file.size() - offset < 4 ||
            load_le<uint16_t>(file.data() + offset) != kMagic)
            fail("mesh " + std::to_string(index) + " has no 0x041C header at its offset");
    }
    std::string mesh;
    try {
        inflate_zlib(file.data() + offset + 4, file.size() - offset - 4, &mesh);
    } catch (const CompressedError& e) {
        fail(e.what());
    }
    Cursor c{mesh, 0, name};
    uint32_t flags = c.get<uint32_t>();
    if (version == 4) {
        size_t end = mesh.find('\0', c.at);
        if (end == std::string::npos) fail("the mesh's name does not end");
        c.at = end + 1;
    }
    uint64_t nv = c.get<uint64_t>(), nf = c.get<uint64_t>();
    const bool dbl = flags & 0x2000, normals = flags & 0x1, uvs = flags & 0x2,
               colours = flags & 0x8;
    const uint64_t per_vertex =
        (3 + (normals ? 3 : 0) + (uvs ? 2 : 0) + (colours ? 3 : 0)) * (dbl ? 8 : 4);
    // The counts must fit in what was decompressed before anything is allocated.
    if (nv > mesh.size() / per_vertex || nf > mesh.size() / 12)
        fail("the counts (" + std::to_string(nv) + " vertices, " + std::to_string(nf) +
             " triangles) exceed the data");
    c.need(nv * per_vertex + nf * 12);
    check_memory(nv * 48 + nf * 12, "the serialized mesh");
    MeshData m;
    m.positions.resize(nv);
    for (auto& p : m.positions) {
        double x = c.real(dbl), y = c.real(dbl), z = c.real(dbl);
        p = Point3(x, y, z);
    }
    if (normals) {
        if (!face_normals) m.normals.resize(nv);
        for (uint64_t i = 0; i < nv; ++i) {
            double x = c.real(dbl), y = c.real(dbl), z = c.real(dbl);
            if (!face_normals) m.normals[i] = Normal3(x, y, z);
        }
    }
    if (uvs) {
        m.uvs.resize(nv);
        for (auto& t : m.uvs) {
            double u = c.real(dbl), v = c.real(dbl);
            t = Point2{u, v};
        }
    }
    if (colours) c.at += nv * 3 * (dbl ? 8 : 4);  // not read
    m.indices.resize(nf);
    for (auto& t : m.indices) {
        for (uint32_t& v : t) {
            v = c.get<uint32_t>();
            if (v >= nv)
                fail("a triangle refers to vertex " + std::to_string(v) + " of " +
                     std::to_string(nv));
        }
    }
    return m;
}

}  // namespace snell
