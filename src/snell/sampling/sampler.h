// Samplers: where the integrators' random numbers come from (pbrt-v4's Sampler). Every
// value is a pure function of (seed, pixel, sample index, dimension): a render split
// into any sample ranges, on any threads, processes or machines, draws the same numbers
// and so gives the same image bit for bit. The exception is the chapter's `jittered`
// sampler, kept so that the Whitted integrator's images never change: its pixel's
// numbers form one stream, so it renders a pixel's samples in order in one pass.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "snell/math/random.h"
#include "snell/math/vector.h"

namespace snell {

class Sampler {
  public:
    virtual ~Sampler() = default;
    // A fresh sampler with the same settings, for another thread.
    virtual std::unique_ptr<Sampler> clone() const = 0;
    // Positions the sampler at sample `index` of `pixel`, dimension 0.
    virtual void start_pixel_sample(Pixel pixel, uint64_t index) = 0;
    virtual double get_1d() = 0;
    virtual Point2 get_2d() = 0;
    // The position inside the pixel, in [0,1)^2 (the first dimensions of a sample).
    virtual Point2 get_pixel_2d() { return get_2d(); }
    // Whether samples may be taken in any order and in separate ranges; false for a
    // sampler whose numbers are one stream per pixel.
    virtual bool splittable() const { return true; }
    int samples_per_pixel() const { return spp_; }

  protected:
    Sampler(int spp, uint64_t seed) : spp_(spp), seed_(seed) {}
    int spp_;
    uint64_t seed_;
};

// Names of the samplers, for messages and the command line.
std::span<const char* const> sampler_names();
// The named sampler for `spp` samples per pixel of an image `width` pixels wide, or
// nullptr for an unknown name.
std::unique_ptr<Sampler> make_sampler(const std::string& name, int spp, uint64_t seed,
                                      int width);

// Another sampler's numbers for the pixel `offset` away: a crop window's pixel (x, y)
// draws what the full image's pixel (x, y) + offset draws.
class OffsetSampler final : public Sampler {
  public:
    OffsetSampler(std::unique_ptr<Sampler> inner, Pixel offset)
        : Sampler(inner->samples_per_pixel(), 0),
          inner_(std::move(inner)),
          offset_(offset) {}
    std::unique_ptr<Sampler> clone() const override {
        return std::make_unique<OffsetSampler>(inner_->clone(), offset_);
    }
    void start_pixel_sample(Pixel p, uint64_t index) override {
        inner_->start_pixel_sample({p.x + offset_.x, p.y + offset_.y}, index);
    }
    double get_1d() override { return inner_->get_1d(); }
    Point2 get_2d() override { return inner_->get_2d(); }
    Point2 get_pixel_2d() override { return inner_->get_pixel_2d(); }
    bool splittable() const override { return inner_->splittable(); }

  private:
    std::unique_ptr<Sampler> inner_;
    Pixel offset_;
};

// Independent uniform numbers: a PCG32 stream per (pixel, sample).
class IndependentSampler final : public Sampler {
  public:
    IndependentSampler(int spp, uint64_t seed) : Sampler(spp, seed), rng_(0) {}
    std::unique_ptr<Sampler> clone() const override {
        return std::make_unique<IndependentSampler>(spp_, seed_);
    }
    void start_pixel_sample(Pixel p, uint64_t index) override;
    double get_1d() override { return rng_.uniform(); }
    Point2 get_2d() override;

  private:
    Rng rng_;
};

// Jittered strata per dimension (pbrt's StratifiedSampler): the spp samples of a pixel
// fall one per stratum of an nx x ny grid for each 2D request (nx * ny = spp) and of spp
// intervals for each 1D request, the strata of different dimensions paired by hashed
// permutations. Sample indices past spp start another such set.
class StratifiedSampler final : public Sampler {
  public:
    StratifiedSampler(int spp, uint64_t seed);
    std::unique_ptr<Sampler> clone() const override {
        return std::make_unique<StratifiedSampler>(spp_, seed_);
    }
    void start_pixel_sample(Pixel p, uint64_t index) override;
    double get_1d() override;
    Point2 get_2d() override;

  private:
    uint64_t hash_dim();
    int nx_, ny_;
    Pixel pixel_;
    uint64_t index_ = 0;
    int dim_ = 0;
    Rng rng_;
};

// Owen-scrambled Sobol points (Burley 2020): each 2D request takes the first two Sobol
// dimensions at an index shuffled by a nested uniform scramble and then scrambled, with
// seeds hashed from (seed, pixel, dimension). The first 2^k samples of every pixel, and
// every aligned block of 2^k, are (0,k,2)-nets in each pair of dimensions; the default
// for the path tracer.
class SobolSampler final : public Sampler {
  public:
    SobolSampler(int spp, uint64_t seed) : Sampler(spp, seed) {}
    std::unique_ptr<Sampler> clone() const override {
        return std::make_unique<SobolSampler>(spp_, seed_);
    }
    void start_pixel_sample(Pixel p, uint64_t index) override;
    double get_1d() override;
    Point2 get_2d() override;

  private:
    uint64_t pixel_hash_ = 0;
    uint32_t index_ = 0;
    int dim_ = 0;
};

// The chapter's jittered pixel grid, exactly as the Whitted integrator has always drawn
// it: one PCG32 stream per pixel; sample k of n lies in cell k of a ceil(sqrt(n))-wide
// grid (the pixel centre when n = 1, drawing nothing); every later number comes from the
// same stream in order.
class JitteredSampler final : public Sampler {
  public:
    JitteredSampler(int spp, uint64_t seed, int width);
    std::unique_ptr<Sampler> clone() const override {
        return std::make_unique<JitteredSampler>(spp_, seed_, width_);
    }
    void start_pixel_sample(Pixel p, uint64_t index) override;
    double get_1d() override { return rng_.uniform(); }
    Point2 get_2d() override;
    Point2 get_pixel_2d() override;
    bool splittable() const override { return false; }

  private:
    int width_, nx_, ny_;
    uint64_t index_ = 0;
    Rng rng_;
};

}  // namespace snell
