// The first two dimensions of Sobol's (0,2)-sequence in base 2 and hash-based Owen
// scrambling (Laine and Karras 2011; the hash of Burley 2020, "Practical Hash-based Owen
// Scrambling"). Any aligned block of 2^k consecutive points of the scrambled sequence is
// a (0,k,2)-net: every elementary interval of area 2^-k holds exactly one point.
#pragma once

#include <array>
#include <cstdint>

namespace snell::sobol {

inline uint32_t reverse_bits(uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
    return __builtin_bswap32(x);
}

// Dimension 0 is the van der Corput radical inverse: the index's bits reversed.
inline uint32_t dim0(uint32_t index) { return reverse_bits(index); }

// Dimension 1: generator matrix from the primitive polynomial x + 1 (direction numbers
// v_k = v_{k-1} ^ (v_{k-1} >> 1), v_1 = 2^31), i.e. Pascal's triangle mod 2; applied a
// byte at a time through tables of the XORs of every subset of eight columns.
inline uint32_t dim1(uint32_t index) {
    static constexpr std::array<std::array<uint32_t, 256>, 4> table = [] {
        std::array<uint32_t, 32> v{};
        v[0] = 1u << 31;
        for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
        std::array<std::array<uint32_t, 256>, 4> t{};
        for (int byte = 0; byte < 4; ++byte)
            for (int b = 0; b < 256; ++b) {
                uint32_t x = 0;
                for (int k = 0; k < 8; ++k)
                    if (b & (1 << k)) x ^= v[byte * 8 + k];
                t[byte][b] = x;
            }
        return t;
    }();
    return table[0][index & 255] ^ table[1][(index >> 8) & 255] ^
           table[2][(index >> 16) & 255] ^ table[3][index >> 24];
}

// Laine and Karras's permutation of bit-reversed values: each bit flipped by a hash of
// the bits before it (the lower ones, here), with Burley's constants.
inline uint32_t laine_karras(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// A random permutation of the binary fractions that keeps every aligned dyadic interval
// an aligned dyadic interval (a nested uniform scramble), chosen by `seed`.
inline uint32_t owen_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(laine_karras(reverse_bits(x), seed));
}

// owen_scramble(dim0(i), seed), with the two reversals of dim0 cancelled.
inline uint32_t scrambled_dim0(uint32_t i, uint32_t seed) {
    return reverse_bits(laine_karras(i, seed));
}

inline double to_unit(uint32_t x) { return x * 0x1p-32; }

}  // namespace snell::sobol
