// The chapter's recursive ray tracer (slides 21-26, 34-35): local colour with shadow rays
// filtered by transparent occluders, then mirror and refracted rays weighted by the
// material (and by Fresnel's R and T), until depth, strength or material stops it.
#pragma once

#include <cstdint>

#include "snell/math/color.h"
#include "snell/math/random.h"
#include "snell/scene/scene.h"

namespace snell {

// Rays traced, by kind.
struct RayCounts {
    uint64_t primary = 0, reflection = 0, refraction = 0, shadow = 0;
    RayCounts& operator+=(const RayCounts& o) {
        primary += o.primary, reflection += o.reflection;
        refraction += o.refraction, shadow += o.shadow;
        return *this;
    }
    uint64_t total() const { return primary + reflection + refraction + shadow; }
};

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
    };
    double ior() const { return size_ ? m_[size_ - 1].ior : 1.0; }
    const Color& absorption() const {
        static const Color kNone{0};
        return size_ ? m_[size_ - 1].absorption : kNone;
    }
    bool contains(uint64_t object) const;
    void push(const Medium& m);  // a full stack drops its outermost entry
    void remove(uint64_t object);
    int size() const { return size_; }

  private:
    Medium m_[kCapacity];
    int size_ = 0;
};

class WhittedIntegrator {
  public:
    explicit WhittedIntegrator(const Scene& scene);
    // Radiance along a primary ray (depth 0).
    Color radiance(const Ray& ray, Rng& rng, RayCounts& counts) const;
    // Radiance along any ray, inside the given media.
    Color trace(const Ray& ray, const MediumStack& media, Rng& rng,
                RayCounts& counts) const;
    // Fraction of light that passes from `from` (leaving shape/prim) along unit `wi` for
    // `dist`: the product of (1 - opacity) * colour over every surface crossed, zero once
    // it falls below the shadow cutoff (slide 35).
    Color penetration(const Ray& shadow_ray, double dist, RayCounts& counts) const;

  private:
    Color local_color(const Ray& ray, const IsectPoint& isect, const Normal3& n,
                      const Color& surface, Rng& rng, RayCounts& counts) const;

    const Scene& scene_;
    const RenderOptions& opt_;
    bool all_opaque_ = true;
};

}  // namespace snell
