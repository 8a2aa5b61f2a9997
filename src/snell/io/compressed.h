// Compressed inputs, by zlib: gzip files (pbrt-v4 scenes ship meshes as .ply.gz) and raw
// zlib streams (the meshes inside Mitsuba's .serialized files). Decompression stops at
// the memory limit (util/memory_limit.h), so a small file cannot expand without bound.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace snell {

// A damaged stream, or one larger than the limit; the message names no file.
struct CompressedError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Whether the file starts with gzip's magic bytes (1f 8b).
bool is_gzip_file(const std::string& path);

// The decompressed content of a gzip file (all its members, as gunzip writes them).
std::string read_gzip_file(const std::string& path);

// Inflates the zlib stream that starts at data[0] (at most n bytes) into *out (appended).
// Returns the number of input bytes the stream took.
size_t inflate_zlib(const char* data, size_t n, std::string* out);

}  // namespace snell
