// A BSDF at a surface point: a weighted sum of lobes in one shading frame (Mitsuba 3's
// BSDF interface: eval / sample / pdf with lobe flags). Sampling picks one lobe in
// proportion to its weight times its albedo and returns the whole sum's value and the
// mixture's density (the one-sample balance of the lobes), so sums of lobes, mixtures of
// materials and layered models all sample without bias. Directions are in world space.
#pragma once

#include <array>
#include <optional>

#include "snell/math/frame.h"
#include "snell/shading/bxdf.h"

namespace snell {

class Bsdf {
  public:
    static constexpr int kMaxLobes = 8;

    Bsdf() = default;
    // `shading`: the frame of the shading normal; `ng`: the geometric normal (unit).
    Bsdf(const Frame& shading, const Normal3& ng) : frame_(shading), ng_(ng) {}
    // Empties the BSDF for another point (the lobes' storage is reused untouched).
    void reset(const Frame& shading, const Normal3& ng) {
        frame_ = shading;
        ng_ = ng;
        n_ = 0;
    }

    // Adds weight * lobe; lobes beyond kMaxLobes are dropped (the weight goes nowhere).
    void add(const Lobe& lobe, const Color& weight);
    int lobe_count() const { return n_; }
    bool empty() const { return n_ == 0; }
    uint32_t flags() const;
    bool has_non_specular() const;
    const Frame& frame() const { return frame_; }
    const Normal3& geometric_normal() const { return ng_; }

    Vector3 to_local(const Vector3& w) const { return frame_.to_local(w); }
    Vector3 to_world(const Vector3& w) const { return frame_.from_local(w); }

    // The BSDF's value for the pair (no delta lobes).
    Color f(const Vector3& wo, const Vector3& wi,
            TransportMode mode = TransportMode::kRadiance,
            SampleLobes lobes = SampleLobes::kAll) const;
    // A direction wi given wo, from uc (lobe choice) and u; `lobes` restricts the choice.
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode mode = TransportMode::kRadiance,
                                     SampleLobes lobes = SampleLobes::kAll) const;
    // f and pdf together (one pass over the lobes): the value, and *pdf the density.
    Color eval(const Vector3& wo, const Vector3& wi, double* pdf,
               TransportMode mode = TransportMode::kRadiance,
               SampleLobes lobes = SampleLobes::kAll) const;
    // The density with which sample() returns wi (no delta lobes).
    double pdf(const Vector3& wo, const Vector3& wi,
               TransportMode mode = TransportMode::kRadiance,
               SampleLobes lobes = SampleLobes::kAll) const;
    // Sum of the lobes' weighted albedo estimates (for AOVs and lobe selection).
    Color albedo() const;
    Color diffuse_albedo() const;

  private:
    struct Component {
        Lobe lobe;
        Color weight;
        double select;  // relative probability of sampling this lobe
        uint32_t flags;
    };
    double select_total(SampleLobes lobes) const;
    int eligible_count(SampleLobes lobes) const;

    Frame frame_;
    Normal3 ng_;
    Component c_[kMaxLobes];  // the first n_ are set; no per-point zeroing
    int n_ = 0;
};

}  // namespace snell
