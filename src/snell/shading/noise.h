// Perlin's noise and the procedural textures built from it, as pbrt-v4 defines them
// (pbrt-v4's util/noise.cpp and textures.h): gradient noise on the integer lattice with
// Perlin's permutation table and quintic fade, fractional Brownian motion (a sum of
// octaves, each at 1.99 times the last one's frequency and `roughness` times its
// weight), turbulence (the same sum of absolute values), and pbrt's "windy" waves.
//
// pbrt-v4 drops the octaves finer than a pixel's footprint, found from ray
// differentials; snell has none, so every octave is summed, as pbrt-v4 does for a
// footprint below 2^-(octaves + 1) texture units.
#pragma once

#include <optional>

#include "snell/math/transform.h"
#include "snell/shading/texture.h"

namespace snell {

// Perlin's improved noise at p: 0 on every lattice point, within about [-1, 1].
double perlin_noise(const Point3& p);
// sum_{i < octaves} omega^i noise(1.99^i p).
double fbm(const Point3& p, double omega, int octaves);
// sum_{i < octaves} omega^i |noise(1.99^i p)| + 0.2 omega^octaves (pbrt-v4's turbulence
// with every octave kept; its last term stands for the octaves left out).
double turbulence(const Point3& p, double omega, int octaves);
// |fbm(p / 10, 0.5, 3)| fbm(p, 0.5, 6): waves whose height varies with the wind.
double windy(const Point3& p);

enum class NoiseKind { kFbm, kWrinkled, kWindy };

// A grey texture of one of the above, evaluated in the texture's space: the hit's point
// in the object's own frame (as the 3D checker) or, given a transform placing the
// texture, the world point taken into it (pbrt-v4's 3D texture mapping).
class NoiseTexture final : public Texture {
  public:
    NoiseTexture(NoiseKind kind, int octaves, double roughness,
                 std::optional<Transform> texture_from_world);
    Color evaluate(const IsectPoint& isect) const override;
    Color average() const override { return Color(average_); }
    double value(const Point3& p) const;

  private:
    NoiseKind kind_;
    int octaves_;
    double roughness_;
    std::optional<Transform> texture_from_world_;
    double average_ = 0;
};

}  // namespace snell
