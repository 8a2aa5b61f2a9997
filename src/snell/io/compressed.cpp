#include "snell/io/compressed.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "snell/util/memory_limit.h"

namespace snell {

namespace {

// Inflates with zlib's window bits (15 + 16: gzip; 15: zlib).
size_t inflate_into(const char* data, size_t n, std::string* out, int window_bits,
                    bool all_members) {
    z_stream z{};
    if (inflateInit2(&z, window_bits) != Z_OK) throw CompressedError("zlib cannot start");
    struct End {
        z_stream* z;
        ~End() { inflateEnd(z); }
    } end{&z};
    const uint64_t limit = memory_limit();
    size_t fed = 0;  // input handed to zlib so far (in pieces: it counts in 32 bits)
    char buf[1 << 16];
    for (;;) {
        if (z.avail_in == 0 && fed < n) {
            size_t chunk = std::min<size_t>(n - fed, size_t(1) << 30);
            z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data + fed));
            z.avail_in = static_cast<uInt>(chunk);
            fed += chunk;
        }
        z.next_out = reinterpret_cast<Bytef*>(buf);
        z.avail_out = sizeof buf;
        int rc = inflate(&z, Z_NO_FLUSH);
        out->append(buf, sizeof buf - z.avail_out);
        if (out->size() > limit)
            throw CompressedError(over_memory_limit(out->size(), "decompressing it"));
        if (rc == Z_STREAM_END) {
            size_t used = fed - z.avail_in;
            // A gzip file may hold several members, one after another.
            if (!all_members || used + 1 >= n ||
                !(uint8_t(data[used]) == 0x1f && uint8_t(data[used + 1]) == 0x8b))
                return used;
            inflateReset(&z);
            continue;
        }
        if (rc == Z_BUF_ERROR && z.avail_in == 0 && fed == n)
            throw CompressedError("the compressed data ends early");
        if (rc != Z_OK && rc != Z_BUF_ERROR)
            throw CompressedError(std::string("damaged compressed data (") +
                                  (z.msg ? z.msg : "zlib error") + ")");
    }
}

}  // namespace

bool is_gzip_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char m[2] = {0, 0};
    in.read(reinterpret_cast<char*>(m), 2);
    return in.gcount() == 2 && m[0] == 0x1f && m[1] == 0x8b;
}

std::string read_gzip_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw CompressedError(std::string("cannot open it: ") + std::strerror(errno));
    std::string packed((std::istreambuf_iterator<char>(in)),
                       std::istreambuf_iterator<char>());
    std::string out;
    inflate_into(packed.data(), packed.size(), &out, 15 + 16, true);
    return out;
}

size_t inflate_zlib(const char* data, size_t n, std::string* out) {
    return inflate_into(data, n, out, 15, false);
}

}  // namespace snell
