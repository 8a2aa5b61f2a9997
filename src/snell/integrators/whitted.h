// The chapter's recursive ray tracer (slides 21-26, 34-35): local colour with shadow rays
// filtered by transparent occluders, then mirror and refracted rays weighted by the
// material (and by Fresnel's R and T), until depth, strength or material stops it.
#pragma once

#include <cstdint>

#include "snell/integrators/integrator.h"
#include "snell/math/color.h"
#include "snell/scene/scene.h"

namespace snell {

// The transmissive objects a ray is inside, innermost last (Schmidt and Budge 2002,
// "Simple nested dielectrics in ray traced images"): the index on each side of an
// interface comes from here, so nested and touching dielectrics refract correctly.
class MediumStack {
  public:
    static constexpr int kCapacity = 16;
    struct Medium {
        uint64_t object;  // IsectPoint::object_key
        double ior;
        Color absorption;
        const snell::Medium* volume = nullptr;  // participating medium inside (volpath)
    };
    double ior() const { return size_ ? m_[size_ - 1].ior : 1.0; }
    const Color& absorption() const {
        static const Color kNone{0};
        return size_ ? m_[size_ - 1].absorption : kNone;
    }
    // Multiplies *w by the innermost medium's Beer-Lambert transmittance over distance
    // d (at a spectral path's wavelengths, its coefficients uplifted); leaves it where
    // the medium does not absorb.
    void absorb(double d, Color* w, const SampledWavelengths* lambda = nullptr) const {
        const Color& sigma = absorption();
        if (!sigma.is_black())
            *w *= beer_lambert(lambda ? lambda->unbounded(sigma) : sigma, d);
    }
    // The participating medium where the ray is: the innermost object's, or the base
    // (the camera's medium) outside every object.
    const snell::Medium* volume() const { return size_ ? m_[size_ - 1].volume : base_; }
    void set_base(const snell::Medium* m) { base_ = m; }
    bool contains(uint64_t object) const;
    void push(const Medium& m);  // a full stack drops its outermost entry
    void remove(uint64_t object);
    int size() const { return size_; }

  private:
    Medium m_[kCapacity];
    int size_ = 0;
    const snell::Medium* base_ = nullptr;
};

// The chapter's ray: where it goes, plus its strength (the product of the weights along
// its path, 15.22's ray importance) and its recursion depth (primary ray = 0).
struct WhittedRay {
    Ray ray;
    double strength = 1;
    int depth = 0;
};

class WhittedIntegrator final : public TileIntegrator {
  public:
    WhittedIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                      std::unique_ptr<Filter> filter);
    // With render.antialias, the adaptive corner subdivision (one pass); otherwise the
    // tile loop of render.samples samples per pixel.
    void render(uint64_t first, uint64_t end, Film* film, std::atomic<uint64_t>* done,
                std::vector<ThreadStats>* stats) override;
    bool splittable() const override {
        return opt_.antialias_depth == 0 && TileIntegrator::splittable();
    }
    std::string unsplittable_reason() const override;
    // Radiance along a primary ray (depth 0).
    Color li(const Ray& ray, Sampler& sampler, ThreadStats& stats, AovSample* aov,
             SampledWavelengths* lambda) const override;
    // Radiance along any ray, inside the given media (the chapter's raytrace()).
    Color trace(const WhittedRay& ray, const MediumStack& media, Sampler& sampler,
                RayCounts& counts) const;
    // Fraction of light that passes from `from` (leaving shape/prim) along unit `wi` for
    // `dist`: the product of (1 - opacity) * colour over every surface crossed, zero once
    // it falls below the shadow cutoff (slide 35).
    Color penetration(const Ray& shadow_ray, double dist, RayCounts& counts) const;

  private:
    void render_adaptive(Film* film, std::atomic<uint64_t>* done,
                         std::vector<ThreadStats>* stats);
    Color local_color(const WhittedRay& ray, const IsectPoint& isect, const Normal3& n,
                      const Color& surface, Sampler& sampler, RayCounts& counts) const;
    Color miss(const Ray& ray) const;

    const RenderOptions& opt_;
    bool all_opaque_ = true;
};

}  // namespace snell
