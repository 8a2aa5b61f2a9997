#include "snell/sampling/sampler.h"

#include <cmath>

#include "snell/sampling/sobol.h"
#include "snell/sampling/warp.h"

namespace snell {
namespace {

constexpr const char* kNames[] = {"independent", "stratified", "sobol", "jittered"};

uint64_t pixel_key(Pixel p) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(p.y)) << 32) |
           static_cast<uint32_t>(p.x);
}

// Element i of a random permutation of [0, n) chosen by `seed` (Kensler 2013,
// "Correlated Multi-Jittered Sampling": a hash-based bijection on the next power of two,
// cycle-walked back into [0, n)).
uint32_t permutation_element(uint32_t i, uint32_t n, uint32_t seed) {
    if (n <= 1) return 0;
    uint32_t w = n - 1;
    w |= w >> 1, w |= w >> 2, w |= w >> 4, w |= w >> 8, w |= w >> 16;
    do {
        i ^= seed;
        i *= 0xe170893d;
        i ^= seed >> 16;
        i ^= (i & w) >> 4;
        i ^= seed >> 8;
        i *= 0x0929eb3f;
        i ^= seed >> 23;
        i ^= (i & w) >> 1;
        i *= 1 | seed >> 27;
        i *= 0x6935fa69;
        i ^= (i & w) >> 11;
        i *= 0x74dcb303;
        i ^= (i & w) >> 2;
        i *= 0x9e501cc3;
        i ^= (i & w) >> 2;
        i *= 0xc860a3df;
        i &= w;
        i ^= i >> 5;
    } while (i >= n);
    return (i + seed) % n;
}

double clamp_unit(double x) { return std::min(x, kOneMinusEpsilon); }

}  // namespace

std::span<const char* const> sampler_names() { return kNames; }

std::unique_ptr<Sampler> make_sampler(const std::string& name, int spp, uint64_t seed,
                                      int width) {
    if (name == "independent") return std::make_unique<IndependentSampler>(spp, seed);
    if (name == "stratified") return std::make_unique<StratifiedSampler>(spp, seed);
    if (name == "sobol") return std::make_unique<SobolSampler>(spp, seed);
    if (name == "jittered") return std::make_unique<JitteredSampler>(spp, seed, width);
    return nullptr;
}

// --- independent ---

void IndependentSampler::start_pixel_sample(Pixel p, uint64_t index) {
    rng_ = Rng(hash_values({seed_, pixel_key(p), index}), index);
}

Point2 IndependentSampler::get_2d() {
    double x = rng_.uniform();
    double y = rng_.uniform();
    return {x, y};
}

// --- stratified ---

StratifiedSampler::StratifiedSampler(int spp, uint64_t seed)
    : Sampler(spp, seed), rng_(0) {
    // The most square factorization nx * ny = spp.
    nx_ = static_cast<int>(std::sqrt(double(spp)));
    while (spp % nx_ != 0) --nx_;
    ny_ = spp / nx_;
}

void StratifiedSampler::start_pixel_sample(Pixel p, uint64_t index) {
    pixel_ = p;
    index_ = index;
    dim_ = 0;
    rng_ = Rng(hash_values({seed_, pixel_key(p), index, 1}), index);
}

uint64_t StratifiedSampler::hash_dim() {
    // Each set of spp samples (index / spp) pairs its strata afresh.
    return hash_values({seed_, pixel_key(pixel_), uint64_t(dim_++), index_ / spp_});
}

double StratifiedSampler::get_1d() {
    uint32_t s = permutation_element(static_cast<uint32_t>(index_ % spp_),
                                     static_cast<uint32_t>(spp_),
                                     static_cast<uint32_t>(hash_dim()));
    return clamp_unit((s + rng_.uniform()) / spp_);
}

Point2 StratifiedSampler::get_2d() {
    uint32_t s = permutation_element(static_cast<uint32_t>(index_ % spp_),
                                     static_cast<uint32_t>(spp_),
                                     static_cast<uint32_t>(hash_dim()));
    int sx = static_cast<int>(s % nx_), sy = static_cast<int>(s / nx_);
    double jx = rng_.uniform();
    double jy = rng_.uniform();
    return {clamp_unit((sx + jx) / nx_), clamp_unit((sy + jy) / ny_)};
}

// --- sobol ---

void SobolSampler::start_pixel_sample(Pixel p, uint64_t index) {
    pixel_hash_ = hash_values({seed_, pixel_key(p)});
    index_ = static_cast<uint32_t>(index);
    dim_ = 0;
}

Point2 SobolSampler::get_2d() {
    // Three independent 32-bit seeds for this (pixel, dimension): the index shuffle and
    // the two coordinates' scrambles.
    uint64_t h = mix64(pixel_hash_ + 0x9E3779B97F4A7C15ull * uint64_t(++dim_));
    uint32_t i = sobol::owen_scramble(index_, static_cast<uint32_t>(h));
    uint32_t x = sobol::scrambled_dim0(i, static_cast<uint32_t>(h >> 32));
    uint32_t y = sobol::owen_scramble(sobol::dim1(i), static_cast<uint32_t>(mix64(h)));
    return {sobol::to_unit(x), sobol::to_unit(y)};
}

double SobolSampler::get_1d() {
    uint64_t h = mix64(pixel_hash_ + 0x9E3779B97F4A7C15ull * uint64_t(++dim_));
    uint32_t i = sobol::owen_scramble(index_, static_cast<uint32_t>(h));
    return sobol::to_unit(sobol::scrambled_dim0(i, uint32_t(h >> 32)));
}

// --- jittered (the chapter's pixel grid) ---

JitteredSampler::JitteredSampler(int spp, uint64_t seed, int width)
    : Sampler(spp, seed), width_(width), rng_(0) {
    nx_ = static_cast<int>(std::ceil(std::sqrt(double(spp))));
    ny_ = (spp + nx_ - 1) / nx_;
}

void JitteredSampler::start_pixel_sample(Pixel p, uint64_t index) {
    // The stream runs on through a pixel's samples: only sample 0 starts it.
    index_ = index;
    if (index == 0) {
        uint64_t pixel = uint64_t(p.y) * uint64_t(width_) + uint64_t(p.x);
        rng_ = Rng(mix64(seed_) ^ pixel, pixel);
    }
}

Point2 JitteredSampler::get_2d() {
    double x = rng_.uniform();
    double y = rng_.uniform();
    return {x, y};
}

Point2 JitteredSampler::get_pixel_2d() {
    if (spp_ == 1) return {0.5, 0.5};
    int k = static_cast<int>(index_);
    double sx = (k % nx_ + rng_.uniform()) / nx_;
    double sy = (k / nx_ + rng_.uniform()) / ny_;
    return {sx, sy};
}

}  // namespace snell
