// The film: per pixel, the weighted sums of the samples that reached it (pbrt-v4's
// rgbSum and weightSum) and their count, and the sums behind the arbitrary output
// variables. Sums are kept in fixed point (128-bit integers with 72 fraction bits), so
// that adding is exact and associative: films of disjoint sample ranges, rendered on
// any threads, processes or machines, merge into bit for bit the film one render would
// make. A sample's value is rounded to 2^-72 once, when it is added (exact for any
// double above 2^-19); magnitudes are limited to kMaxSampleValue per sample, and the sums
// hold 2^22 samples of it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "snell/image/image.h"
#include "snell/math/vector.h"
#include "snell/util/huge_pages.h"

namespace snell {

// The arbitrary output variables a film can keep, as bits of a mask.
enum AovBits : uint32_t {
    kAovAlbedo = 1,    // reflectance of the first non-specular surface seen
    kAovNormal = 2,    // world-space shading normal of the first surface seen
    kAovDepth = 4,     // distance along the camera ray to the first surface
    kAovVariance = 8,  // variance of the pixel's estimate (of its luminance)
};

// What the first hit of a camera path shows, for the AOVs.
struct AovSample {
    Color albedo;
    Vector3 normal;
    double depth = 0;
};

constexpr double kMaxSampleValue = 0x1p33;

class Film {
  public:
    Film() = default;
    Film(int width, int height, uint32_t aovs = 0);
    // The bytes a film of this size holds (the memory limit is checked against it).
    static uint64_t bytes_needed(int width, int height, uint32_t aovs);
    int width() const { return width_; }
    int height() const { return height_; }
    uint32_t aovs() const { return aovs_; }

    // Adds one sample of radiance L with filter weight w (finite, |L| and |w| at most
    // kMaxSampleValue: the integrators clamp and count what is not).
    void add_sample(int x, int y, const Color& L, double w,
                    const AovSample* aov = nullptr);
    // Adds every sum of `other` (same size and AOVs): exact, in any order.
    void merge(const Film& other);

    // Splats: radiance that paths traced from the lights add to whatever pixel they
    // reach (pbrt's AddSplat), kept as fixed-point sums like the samples', so that they
    // too add up exactly in any order. enable_splats() before rendering (not
    // thread-safe); add_splat() may be called from any thread at once. A pixel shows its
    // samples' estimate plus its splat sum over its sample count.
    void enable_splats();
    bool has_splats() const { return !splats_.empty(); }
    void add_splat(int x, int y, const Color& L);

    // The pixel's estimate: weighted sum over weight sum (0 where no weight).
    Color pixel(int x, int y) const;
    uint32_t sample_count(int x, int y) const { return count_[index(x, y)]; }
    uint64_t total_samples() const;
    Image image() const;
    // One layer per AOV kept: "albedo" (RGB), "normal" (XYZ), "depth" (Z), "variance"
    // (Y, the variance of the mean of the samples' luminance).
    std::vector<ImageLayer> aov_layers() const;
    // Bit-exact comparison of every sum.
    bool operator==(const Film& other) const;
    // Every sum and count as raw bytes, and back into a film of the same size and AOVs
    // (checkpoints, render/checkpoint.h); read_sums is false if the size is not that.
    // The splat sums follow when there are any (read_sums then enables them).
    void append_sums(std::string* out) const;
    bool read_sums(const unsigned char* data, size_t size);
    // The bytes append_sums appends for a film of this size and AOVs, without splats;
    // splat_bytes() more with them; stored_bytes() for this film.
    static uint64_t sums_bytes(int width, int height, uint32_t aovs);
    static uint64_t splat_bytes(int width, int height);
    uint64_t stored_bytes() const {
        return sums_bytes(width_, height_, aovs_) +
               (has_splats() ? splat_bytes(width_, height_) : 0);
    }
    // The sums of the pixels [x0, x1) x [y0, y1) as bytes, and those bytes added to the
    // same pixels of a film of the same AOVs (exact; false if the size is wrong): how
    // processes send each other tiles (render/distributed.h).
    std::vector<unsigned char> pack(int x0, int y0, int x1, int y1) const;
    bool add_packed(int x0, int y0, int x1, int y1, const unsigned char* data,
                    size_t size);
    // pack(), leaving those pixels' sums zero: a process sends a piece of a tile and
    // renders the tile's next piece into the same pixels.
    std::vector<unsigned char> take(int x0, int y0, int x1, int y1);
    // Every pixel's sums and count back to zero (not the splats): for an estimate that
    // replaces the film's content instead of adding to it (sppm's).
    void clear();
    // Every pixel's splat sums as bytes (empty without splats), and those bytes added to
    // a film of the same size (exact; enables splats; false if the size is wrong): how
    // processes rendering light paths send what landed outside their tiles.
    std::vector<unsigned char> pack_splats() const;
    bool add_packed_splats(const unsigned char* data, size_t size);

  private:
    using Fixed = __int128;
    struct Sums {
        Fixed rgb[3] = {0, 0, 0};
        Fixed weight = 0;
    };
    struct AovSums {
        Fixed albedo[3] = {0, 0, 0};
        Fixed normal[3] = {0, 0, 0};
        Fixed depth = 0;
        Fixed lum = 0, lum2 = 0;  // unweighted: for the variance
    };
    size_t index(int x, int y) const { return size_t(y) * width_ + x; }

    int width_ = 0, height_ = 0;
    uint32_t aovs_ = 0;
    template <class T>
    using Array = std::vector<T, HugePageAllocator<T>>;
    Array<Sums> sums_;
    Array<uint32_t> count_;
    Array<AovSums> aov_sums_;
    struct SplatSums {
        Fixed rgb[3] = {0, 0, 0};
    };
    Array<SplatSums> splats_;  // empty unless enabled
};

}  // namespace snell
