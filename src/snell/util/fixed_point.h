// Exact sums of doubles: each value rounded once to a 128-bit integer with 72 fraction
// bits, so adding is exact and associative and sums made in any order, on any threads
// or machines, agree bit for bit (the film's samples and splats, sppm's photon flux).
// Values must stay below 2^55 in magnitude, and so must their sums.
#pragma once

#include <cmath>
#include <cstdint>
#include <mutex>

namespace snell {

using Fixed = __int128;

// The conversions split the 128 bits in two 64-bit halves, which the processor converts
// directly (the library's __int128 conversions cost several times as much, per sample).
inline Fixed to_fixed(double v) {
    double x = v * 0x1p72;  // |x| < 2^127 within the limits above
    double hi = std::floor(x * 0x1p-64);
    double lo = x - hi * 0x1p64;  // exact: in [0, 2^64)
    return static_cast<Fixed>(static_cast<int64_t>(hi)) * (Fixed(1) << 64) +
           static_cast<Fixed>(static_cast<uint64_t>(lo));
}
// Exact for any value a single to_fixed made (the round trip is the identity); for sums,
// within an ulp, and always the same for the same bits.
inline double from_fixed(Fixed f) {
    int64_t hi = static_cast<int64_t>(f >> 64);
    uint64_t lo = static_cast<uint64_t>(f);
    return (static_cast<double>(hi) * 0x1p64 + static_cast<double>(lo)) * 0x1p-72;
}

// One of 1024 locks, chosen by hashing i: for exact sums many threads add to at once
// (which sum gets which lock does not matter; only that each add holds one).
inline std::mutex& stripe_lock(size_t i) {
    static std::mutex locks[1024];
    return locks[(i * 0x9E3779B97F4A7C15ull) >> 54];
}

}  // namespace snell
