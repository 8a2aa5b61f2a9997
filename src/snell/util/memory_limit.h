// A process-wide cap on the large allocations an input can ask for (the film, decoded
// textures, meshes), so that a file declaring a huge size fails with a message naming
// the size and the limit, before anything is allocated, instead of exhausting memory.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "snell/scene/input_error.h"

namespace snell {

// The default: half of this machine's physical memory.
uint64_t default_memory_limit();
uint64_t memory_limit();
void set_memory_limit(uint64_t bytes);

// "512M", "4G", "1.5GiB", "1000000" (bytes); nullopt when unreadable or zero.
std::optional<uint64_t> parse_memory_size(const std::string& text);
// "6.4 GiB", "512 MiB", "900 bytes".
std::string format_bytes(uint64_t bytes);

// The message for `what` needing `bytes` (empty when within the limit): "<what> needs
// 6.4 GiB, more than the memory limit of 4 GiB (--memory-limit)".
std::string over_memory_limit(uint64_t bytes, const std::string& what);

// Throws InputError with that message when `bytes` exceeds the limit.
void check_memory(uint64_t bytes, const std::string& what);

}  // namespace snell
