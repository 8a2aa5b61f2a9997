#include "targets.h"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "snell/image/image_io.h"
#include "snell/io/mesh_io.h"
#include "snell/io/scene_error.h"
#include "snell/io/scene_loader.h"
#include "snell/io/vdb_reader.h"
#include "snell/io/vol_reader.h"
#include "snell/render/checkpoint.h"
#include "snell/render/renderer.h"
#include "snell/scene/input_error.h"
#include "snell/shading/bxdf.h"
#include "snell/shading/measured.h"
#include "snell/util/memory_limit.h"

namespace snell::fuzz {
namespace {

namespace fs = std::filesystem;

// Inputs that are files go through a file of this process's own, as a user's would.
std::string scratch_file(const std::string& extension, const uint8_t* data, size_t size) {
    fs::path dir =
        fs::temp_directory_path() / ("snell-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    fs::path path = dir / ("input" + extension);
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path.string();
}

// Every target runs under a small memory limit: a declared size past it must be an
// error, never an allocation. The caller's limit is restored afterwards (the test suite
// runs the targets in its own process).
struct SmallMemoryLimit {
    uint64_t saved = memory_limit();
    SmallMemoryLimit() { set_memory_limit(uint64_t(64) << 20); }
    ~SmallMemoryLimit() { set_memory_limit(saved); }
};

void scene(const uint8_t* data, size_t size) {
    SmallMemoryLimit limit;
    std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // Relative paths start at the example scenes' folder, so that seeds' meshes,
        // textures and includes resolve.
        auto s = load_scene_string(text, "fuzz.yaml", SNELL_SOURCE_DIR "/scenes");
        // A few pixels of a short render: the loader's output must also be renderable.
        RenderOptions& o = s->options;
        o.width = std::min(o.width, 6);
        o.height = std::min(o.height, 4);
        o.samples = 1;
        o.max_depth = std::min(o.max_depth, 3);
        o.threads = 1;
        if (!s->prepare()) return;
        RenderRequest req;
        (void)render_film(*s, req, nullptr);
    } catch (const InputError&) {
    }
}

void ply(const uint8_t* data, size_t size) {
    SmallMemoryLimit limit;
    try {
        (void)read_ply(scratch_file(".ply", data, size), "fuzz.ply");
    } catch (const MeshError&) {
    }
}

void obj(const uint8_t* data, size_t size) {
    SmallMemoryLimit limit;
    // The first line after a "#mtl" marker, if any, is the MTL file the OBJ names.
    std::string text(reinterpret_cast<const char*>(data), size);
    std::string mtl;
    if (size_t at = text.find("\n#mtl\n"); at != std::string::npos) {
        mtl = text.substr(at + 6);
        text.resize(at);
    }
    std::string obj_path =
        scratch_file(".obj", reinterpret_cast<const uint8_t*>(text.data()), text.size());
    scratch_file(".mtl", reinterpret_cast<const uint8_t*>(mtl.data()), mtl.size());
    try {
        std::vector<MtlMaterial> mtls;
        (void)read_obj(obj_path, "fuzz.obj", &mtls);
    } catch (const MeshError&) {
    }
}

void bpt(const uint8_t* data, size_t size) {
    SmallMemoryLimit limit;
    try {
        (void)read_bpt(scratch_file(".bpt", data, size), "fuzz.bpt");
    } catch (const MeshError&) {
    }
}

void image(const uint8_t* data, size_t size) {
    SmallMemoryLimit limit;
    try {
        Image im = read_image(scratch_file(".img", data, size));
        // Every pixel is read, so that a decode shorter than the image is found.
        if (im.pixels.size() != size_t(im.width) * size_t(im.height)) std::abort();
        volatile double sum = 0;
        for (const Color& c : im.pixels) sum = sum + c.r + c.g + c.b;
    } catch (const ImageError&) {
    }
}

// A whole-scene file of another renderer's format (`ext`), loaded and rendered small.
void foreign_scene(const char* ext, const uint8_t* data, size_t size) {
    SmallMemoryLimit limit;
    try {
        auto s = load_scene_file(scratch_file(ext, data, size));
        RenderOptions& o = s->options;
        o.width = 4;
        o.height = 3;
        o.samples = 1;
        o.max_depth = 2;
        o.threads = 1;
        if (!s->prepare()) return;
        RenderRequest req;
        (void)render_film(*s, req, nullptr);
    } catch (const InputError&) {
    } catch (const MeshError&) {
    }
}

// A glTF file (binary when it starts with the glb magic) as a whole scene: read, its
// materials and images built, and a few pixels rendered.
void gltf(const uint8_t* data, size_t size) {
    bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    foreign_scene(glb ? ".glb" : ".gltf", data, size);
}

void pbrt(const uint8_t* data, size_t size) { foreign_scene(".pbrt", data, size); }
void mitsuba(const uint8_t* data, size_t size) { foreign_scene(".xml", data, size); }

void checkpoint(const uint8_t* data, size_t size) {
    SmallMemoryLimit limit;
    try {
        Checkpoint c = read_checkpoint(scratch_file(".ckpt", data, size));
        // What was read must be a film that can be continued and shown.
        (void)c.film.image();
    } catch (const InputError&) {
    }
}

// Mitsuba's serialized meshes: the first byte picks the mesh, the rest is the file.
void serialized(const uint8_t* data, size_t size) {
    SmallMemoryLimit limit;
    if (size == 0) return;
    try {
        (void)read_serialized(scratch_file(".serialized", data + 1, size - 1),
                              "fuzz.serialized", data[0] % 4, data[0] & 4);
    } catch (const MeshError&) {
    }
}

// Measured BRDFs (RGL .bsdf tensor files): read, then evaluated and sampled at a few
// directions, so that every table is looked up.
void bsdf(const uint8_t* data, size_t size) {
    SmallMemoryLimit limit;
    try {
        auto b = MeasuredBrdf::load(scratch_file(".bsdf", data, size));
        const Vector3 dirs[] = {
            {0, 0, 1}, {0.6, 0, 0.8}, {-0.36, 0.48, 0.8}, {0.99, 0, 0.141}};
        double lambda[3] = {400, 550, 700};
        for (const Vector3& wo : dirs)
            for (const Vector3& wi : dirs) {
                (void)b->f(wo, wi, nullptr);
                (void)b->f(wo, wi, lambda);
                (void)b->pdf(wo, wi);
            }
        for (const Vector3& wo : dirs)
            for (Point2 u : {Point2{0.1, 0.2}, Point2{0.7, 0.9}, Point2{0.999, 0.001}})
                (void)b->sample(wo, u, lambda);
    } catch (const InputError&) {
    }
}

// OpenVDB density grids (the grid medium's .vdb files), read through OpenVDB into a
// DensityGrid of at most 2^20 points, then looked up.
void vdb(const uint8_t* data, size_t size) {
    if (!vdb_supported()) return;
    SmallMemoryLimit limit;
    DensityGrid grid;
    std::string error =
        read_vdb_density(scratch_file(".vdb", data, size), "", 1 << 20, &grid);
    if (!error.empty()) return;
    for (double t : {0.1, 0.5, 0.9})
        (void)grid.at(grid.box.lo + (grid.box.hi - grid.box.lo) * t);
}

// Mitsuba's .vol grids (the grid medium's .vol files), at most 2^20 voxels, looked up
// and bounded by a majorant grid.
void vol(const uint8_t* data, size_t size) {
    DensityGrid grid;
    std::string error =
        read_mitsuba_vol(scratch_file(".vol", data, size), 1 << 20, &grid);
    if (!error.empty()) return;
    MajorantGrid m = MajorantGrid::build(grid);
    for (double t : {0.0, 0.1, 0.5, 0.9, 1.0})
        (void)grid.at(grid.box.lo + (grid.box.hi - grid.box.lo) * t);
    (void)m.at(m.res[0] - 1, m.res[1] - 1, m.res[2] - 1);
}

}  // namespace

const std::vector<Target>& targets() {
    static const std::vector<Target> t = {
        {"scene", scene},     {"ply", ply},
        {"obj", obj},         {"bpt", bpt},
        {"image", image},     {"checkpoint", checkpoint},
        {"gltf", gltf},       {"pbrt", pbrt},
        {"mitsuba", mitsuba}, {"serialized", serialized},
        {"bsdf", bsdf},       {"vdb", vdb},
        {"vol", vol}};
    return t;
}

const Target* find_target(const std::string& name) {
    for (const Target& t : targets())
        if (name == t.name) return &t;
    return nullptr;
}

}  // namespace snell::fuzz
