#include "snell/render/checkpoint.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "snell/image/image_io.h"
#include "snell/integrators/integrator.h"
#include "snell/scene/input_error.h"
#include "snell/util/memory_limit.h"
#include "snell/version.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'S', 'N', 'E', 'L', 'L', 'C', 'K', 'P'};
constexpr uint32_t kFormatVersion = 3;  // 3: per-tile progress, integrator state
constexpr uint32_t kByteOrder = 0x01020304;

// FNV-1a, 64 bits, continued from `h`.
uint64_t fnv1a(const void* data, size_t n, uint64_t h = 0xcbf29ce484222325ull) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

template <class T>
void put(std::string& out, const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_string(std::string& out, const std::string& s) {
    put(out, static_cast<uint32_t>(s.size()));
    out += s;
}

// Reads from a string, failing with the file's name.
struct Cursor {
    const std::string& data;
    const std::string& path;
    size_t at = 0;
    [[noreturn]] void fail(const std::string& why) const {
        throw InputError("snell: error: cannot resume from '" + path + "': " + why);
    }
    template <class T>
    T get() {
        if (data.size() - at < sizeof(T)) fail("the file is truncated");
        T v;
        std::memcpy(&v, data.data() + at, sizeof v);
        at += sizeof v;
        return v;
    }
    std::string get_string() {
        uint32_t n = get<uint32_t>();
        if (n > 256 || data.size() - at < n) fail("the file is truncated or damaged");
        std::string s = data.substr(at, n);
        at += n;
        return s;
    }
};

}  // namespace

uint64_t checkpoint_hash(const std::string& scene_text, const RenderOptions& o,
                         uint32_t aovs) {
    std::ostringstream s;
    s.precision(17);
    // Every option that can change a pixel, by name (RenderOptions' order).
    s << "width=" << o.width << ";height=" << o.height << ";integrator=" << o.integrator
      << ";max_depth=" << o.max_depth << ";min_strength=" << o.min_strength
      << ";background=" << o.background.r << "," << o.background.g << ","
      << o.background.b << ";ambient=" << o.ambient.r << "," << o.ambient.g << ","
      << o.ambient.b << ";seed=" << o.seed << ";shadow_cutoff=" << o.shadow_cutoff
      << ";sampler=" << o.sampler << ";filter=" << o.filter
      << ";filter_radius=" << o.filter_radius << ";clamp=" << o.clamp
      << ";light_sampler=" << o.light_sampler << ";rr_depth=" << o.rr_depth
      << ";strategy=" << o.strategy << ";terminator_offset=" << o.terminator_offset
      << ";antialias=" << o.antialias_depth << "," << o.antialias_threshold
      << ";aovs=" << aovs << ";";
    std::string opts = s.str();
    return fnv1a(opts.data(), opts.size(), fnv1a(scene_text.data(), scene_text.size()));
}

void write_checkpoint(const std::string& path, const CheckpointState& state,
                      const Film& film) {
    std::string out(kMagic, sizeof kMagic);
    put(out, kFormatVersion);
    put(out, kByteOrder);
    put_string(out, SNELL_VERSION);
    put(out, state.scene_hash);
    put(out, state.next_sample);
    put(out, state.end_sample);
    put(out, state.sampler_samples);
    const bool tiled = !state.tile_next.empty();
    if (tiled &&
        state.tile_next.size() != size_t(tile_count(film.width(), film.height())))
        throw ImageError("cannot write the checkpoint '" + path +
                         "': its tile progress does not match the image");
    put(out, static_cast<uint32_t>((state.open_ended ? 1 : 0) | (tiled ? 2 : 0)));
    put(out, static_cast<int32_t>(film.width()));
    put(out, static_cast<int32_t>(film.height()));
    put(out, film.aovs());
    put(out, film.stored_bytes());
    put(out, static_cast<uint64_t>(state.integrator_state.size()));
    film.append_sums(&out);
    for (uint64_t n : state.tile_next) put(out, n);
    out += state.integrator_state;
    put(out, fnv1a(out.data(), out.size()));

    fs::path target(path);
    fs::path tmp = target.parent_path() / (".snell-" + std::to_string(::getpid()) + "-" +
                                           target.filename().string() + ".tmp");
    PartialOutput partial(tmp.string());
    errno = 0;
    std::ofstream f(tmp, std::ios::binary);
    f.write(out.data(), static_cast<std::streamsize>(out.size()));
    f.close();
    std::error_code ec;
    if (!f) {
        std::string why = errno ? std::strerror(errno) : "write failed";
        fs::remove(tmp, ec);
        throw ImageError("cannot write the checkpoint '" + path + "': " + why);
    }
    fs::rename(tmp, target, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw ImageError("cannot write the checkpoint '" + path + "': " + ec.message());
    }
}

Checkpoint read_checkpoint(const std::string& path) {
    errno = 0;
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f)
        throw InputError("snell: error: cannot resume from '" + path +
                         "': " + (errno ? std::strerror(errno) : "cannot open it"));
    const std::streamoff file_size = f.tellg();
    f.seekg(0);
    // The header first (at most a few hundred bytes), then, once the size it implies
    // matches the file's, the rest.
    std::string data(size_t(std::clamp<std::streamoff>(file_size, 0, 512)), '\0');
    f.read(data.data(), static_cast<std::streamsize>(data.size()));
    data.resize(size_t(f.gcount()));
    Cursor in{data, path};
    if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic))
        in.fail("not a snell checkpoint");
    in.at = sizeof kMagic;
    uint32_t format = in.get<uint32_t>();
    if (format != kFormatVersion)
        in.fail("it has checkpoint format " + std::to_string(format) +
                "; this snell reads " + std::to_string(kFormatVersion));
    if (in.get<uint32_t>() != kByteOrder)
        in.fail("it was written on a machine of another byte order");
    std::string version = in.get_string();
    if (version != SNELL_VERSION)
        in.fail("it was written by snell " + version + "; this is snell " +
                SNELL_VERSION);
    Checkpoint c;
    CheckpointState& s = c.state;
    s.scene_hash = in.get<uint64_t>();
    s.next_sample = in.get<uint64_t>();
    s.end_sample = in.get<uint64_t>();
    s.sampler_samples = in.get<uint64_t>();
    uint32_t flags = in.get<uint32_t>();
    s.open_ended = flags & 1;
    const bool tiled = flags & 2;
    int32_t width = in.get<int32_t>(), height = in.get<int32_t>();
    uint32_t aovs = in.get<uint32_t>();
    uint64_t bytes = in.get<uint64_t>();
    uint64_t state_bytes = in.get<uint64_t>();
    if (width < 1 || height < 1 || int64_t(width) * height > kMaxPixels || aovs > 15 ||
        flags > 3 || s.next_sample > s.end_sample || s.end_sample > (uint64_t(1) << 22) ||
        s.sampler_samples < 1 || s.sampler_samples > (uint64_t(1) << 22) ||
        (bytes != Film::sums_bytes(width, height, aovs) &&
         bytes !=
             Film::sums_bytes(width, height, aovs) + Film::splat_bytes(width, height)))
        in.fail("the file is damaged");
    // An integrator's state is at most a few hundred bytes a pixel (sppm's is 64).
    if (state_bytes > uint64_t(width) * uint64_t(height) * 512 + 4096)
        in.fail("the file is damaged (its integrator state is too large)");
    const size_t header = in.at;
    const uint64_t tiles = tiled ? uint64_t(tile_count(width, height)) : 0;
    const uint64_t expected = header + bytes + 8 * tiles + state_bytes + 8;
    if (uint64_t(file_size) != expected)
        in.fail("the file is truncated or damaged (it has " + std::to_string(file_size) +
                " bytes, its header says " + std::to_string(expected) + ")");
    // The file's bytes and the film they fill, both held at once.
    if (std::string m = over_memory_limit(
            bytes + state_bytes + Film::bytes_needed(width, height, aovs),
            "the checkpoint's film");
        !m.empty())
        in.fail(m);
    data.resize(size_t(file_size));
    f.seekg(0);
    if (!f.read(data.data(), file_size)) in.fail("the file is truncated");
    uint64_t stored;
    std::memcpy(&stored, data.data() + data.size() - 8, 8);
    if (fnv1a(data.data(), data.size() - 8) != stored)
        in.fail("the file is truncated or damaged (its checksum does not match)");
    c.film = Film(width, height, aovs);
    if (!c.film.read_sums(reinterpret_cast<const unsigned char*>(data.data()) + header,
                          size_t(bytes)))
        in.fail("the file is damaged (its film does not match its size)");
    in.at = header + size_t(bytes);
    s.tile_next.resize(size_t(tiles));
    for (uint64_t& n : s.tile_next) {
        n = in.get<uint64_t>();
        if (n < s.next_sample || n > s.end_sample)
            in.fail("the file is damaged (a tile's progress lies outside its samples)");
    }
    s.integrator_state = data.substr(in.at, size_t(state_bytes));
    return c;
}

}  // namespace snell
