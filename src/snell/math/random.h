// Deterministic random numbers: PCG32 (O'Neill 2014), and hashes that derive independent
// seeds from (scene seed, pixel, sample index, dimension), so that an image does not
// depend on which thread or process rendered which sample.
#pragma once

#include <cstdint>
#include <initializer_list>

namespace snell {

// SplitMix64 finalizer: a good 64-bit mix for deriving independent seeds.
constexpr uint64_t mix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// A hash of several 64-bit values (order matters).
constexpr uint64_t hash_values(std::initializer_list<uint64_t> values) {
    uint64_t h = 0x243F6A8885A308D3ull;
    for (uint64_t v : values) h = mix64(h ^ mix64(v));
    return h;
}

class Rng {
  public:
    explicit Rng(uint64_t seed, uint64_t stream = 0) {
        state_ = 0;
        inc_ = (stream << 1u) | 1u;
        next_u32();
        state_ += mix64(seed);
        next_u32();
    }
    uint32_t next_u32() {
        uint64_t old = state_;
        state_ = old * 6364136223846793005ull + inc_;
        uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((-rot) & 31));
    }
    // Uniform in [0, 1).
    double uniform() {
        uint64_t hi = next_u32(), lo = next_u32();
        return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1.0p-53;
    }

  private:
    uint64_t state_, inc_;
};

}  // namespace snell
