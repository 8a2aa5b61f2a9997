// Participating media (the chapter's "scattering", slide 70): a homogeneous medium of
// absorption sigma_a, scattering sigma_s and emission Le per unit length, with the
// Henyey-Greenstein phase function. Media fill closed objects (`interior`) and the space
// around the camera (`camera.medium`); the `volpath` integrator samples them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "snell/math/bounds.h"
#include "snell/math/color.h"
#include "snell/math/ray.h"
#include "snell/math/transform.h"
#include "snell/math/vector.h"
#include "snell/spectrum/wavelengths.h"

namespace snell {

// Henyey and Greenstein (1941): p(wo, wi) = (1 - g^2) / (4 pi (1 + g^2 + 2 g cos)^1.5)
// with cos = dot(wo, wi), wo pointing back along the incoming ray (pbrt's convention):
// g > 0 scatters forward (wi near -wo). Normalized over the sphere.
struct HenyeyGreenstein {
    double g = 0;
    double p(const Vector3& wo, const Vector3& wi) const;
    // A direction distributed exactly as p (so f / pdf = 1); *pdf = p(wo, wi).
    Vector3 sample(const Vector3& wo, const Point2& u, double* pdf) const;
};

// A density on a regular grid over a box of the grid's own space (x fastest, then y,
// then z), trilinearly interpolated and zero outside the box. The grid's space is the
// world's through grid_from_world, any affine map (identity: the world's own axes).
struct DensityGrid {
    // Where the values sit in the box. kCorners: at points spanning it corner to corner
    // (point i of n at lo + i (hi - lo) / (n - 1)). kVoxels: at the centres of the n
    // equal cells that divide it, each edge value held out to the box's faces (a texture
    // with clamped coordinates, as Mitsuba's gridvolume).
    enum class Layout { kCorners, kVoxels };
    int nx = 0, ny = 0, nz = 0;
    std::vector<float> values;
    Bounds3 box;
    Layout layout = Layout::kCorners;
    Transform grid_from_world;
    float max_value = 0;
    // The density at p, a point of the grid's space; at_world at a point of the world.
    double at(const Point3& p) const;
    double at_world(const Point3& p) const { return at(grid_from_world(p)); }
    // Along axis a, the grid coordinate (point i at i) of a coordinate x of the grid's
    // space; false outside the box (or NaN).
    bool coordinate(int a, double x, double* g) const;
};

// Upper bounds of a DensityGrid's density over the cells of a coarse grid spanning the
// same box (pbrt-v4's MajorantGrid; 16 cells per axis by default, fewer where the grid
// has fewer points). A cell bounds every
// grid point whose trilinear support reaches into it, so it bounds the density
// everywhere inside it. Tracking samples each cell a ray crosses at that cell's own
// bound: empty space costs no collisions, thin smoke beside dense smoke few.
struct MajorantGrid {
    int res[3] = {1, 1, 1};
    std::vector<float> bound;  // per cell, x fastest
    Bounds3 box;               // the density grid's, in its space
    static MajorantGrid build(const DensityGrid& grid, int max_res = 16);
    float at(int x, int y, int z) const {
        return bound[(size_t(z) * res[1] + y) * res[0] + x];
    }
};

// The cells a ray crosses over [t0, t1] (inside the grid's box), in order, as segments
// [ta, tb] with the cell's density bound: a 3D DDA (Amanatides and Woo 1987).
class MajorantSegments {
  public:
    MajorantSegments(const MajorantGrid& grid, const Ray& ray, double t0, double t1);
    bool next(double* ta, double* tb, double* bound);

  private:
    const MajorantGrid* grid_;
    double t_, t1_;
    int cell_[3], step_[3], stop_[3];
    double next_[3], delta_[3];
    bool done_;
};

// A participating medium: homogeneous (the same coefficients everywhere inside), or a
// density grid scaling sigma_a, sigma_s and the emission point by point. Rays sample it
// through sample_ray and transmittance_ray, which take their random numbers from u():
// closed forms for a homogeneous medium; delta tracking and ratio tracking for a grid
// (Woodcock et al. 1965; Novak et al. 2014; null collisions weighted per channel as in
// Kutz et al. 2017), against sigma_t's largest channel times the majorant grid's bound
// in each cell the ray crosses.
// A medium's coefficients as a path sees them: RGB, or at a spectral path's wavelengths
// (sigma_a and sigma_s uplifted as unbounded spectra, Le as an illuminant).
struct MediumCoefficients {
    Color sigma_a, sigma_s, sigma_t, Le;
    double sigma_t_max =
        0;  // sigma_t's largest channel: times a density bound, the majorant
};

class Medium {
  public:
    Medium(std::string name, const Color& sigma_a, const Color& sigma_s, double g,
           const Color& Le, std::shared_ptr<const DensityGrid> grid = nullptr,
           int majorant_cells = 16);
    bool homogeneous() const { return grid_ == nullptr; }
    const DensityGrid* grid() const { return grid_.get(); }
    const MajorantGrid& majorants() const { return majorants_; }
    const std::string& name() const { return name_; }
    const Color& sigma_a() const { return rgb_.sigma_a; }
    const Color& sigma_s() const { return rgb_.sigma_s; }
    const Color& sigma_t() const { return rgb_.sigma_t; }
    const HenyeyGreenstein& phase() const { return phase_; }
    bool emissive() const { return !rgb_.Le.is_black(); }
    // The coefficients in RGB (lambda null) or at a spectral path's wavelengths; every
    // method below takes the same optional lambda.
    MediumCoefficients coefficients(const SampledWavelengths* lambda) const;

    // Beer-Lambert transmittance over distance d: exp(-sigma_t d) per channel.
    Color transmittance(double d, const SampledWavelengths* lambda = nullptr) const {
        return transmittance(coeffs(lambda), d);
    }
    // The emission a ray gathers over [0, d]: the integral of Tr(s) sigma_a Le ds,
    // sigma_a Le (1 - exp(-sigma_t d)) / sigma_t per channel (sigma_a Le d where
    // sigma_t = 0).
    Color emission(double d, const SampledWavelengths* lambda = nullptr) const {
        return emission(coeffs(lambda), d);
    }

    // Distance sampling with spectral MIS over the channels (pbrt-v3's
    // HomogeneousMedium::Sample): a channel chosen by u_channel, a free-flight distance
    // by exp(-sigma_t[c] t); the density is the mean over the channels. A distance below
    // tmax is a scattering event (weight Tr sigma_s / pdf); otherwise the ray reaches
    // tmax (weight Tr / P(t >= tmax)). A medium that only absorbs never scatters: the
    // weight is then its transmittance to tmax.
    struct Sample {
        bool scattered = false;
        double t = 0;
        Color weight{1};
    };
    Sample sample(double tmax, double u_channel, double u_distance,
                  const SampledWavelengths* lambda = nullptr) const {
        return sample(coeffs(lambda), tmax, u_channel, u_distance);
    }

    // Along ray (unit direction) up to tmax, for either kind: the event, and in
    // *emitted the emission gathered on the way (already weighted, to be added times
    // the path's throughput before `weight`).
    template <class U>
    Sample sample_ray(const Ray& ray, double tmax, U&& u, Color* emitted,
                      const SampledWavelengths* lambda = nullptr) const;
    // Transmittance along ray over [0, tmax]: exact for a homogeneous medium, ratio
    // tracking (unbiased) for a grid.
    template <class U>
    Color transmittance_ray(const Ray& ray, double tmax, U&& u,
                            const SampledWavelengths* lambda = nullptr) const;
    // The same by delta tracking (a 0 or weighted-1 estimate per call; for tests).
    template <class U>
    Color transmittance_delta(const Ray& ray, double tmax, U&& u,
                              const SampledWavelengths* lambda = nullptr) const;

  private:
    // The tentative collisions of null-collision tracking in the grid along ray over
    // [0, tmax], against sigma_t_max times each majorant cell's bound: at(t, density,
    // majorant) at each, returning false to stop. kLeft: the ray left the grid;
    // kStopped: `at` stopped it; kRunaway: past 2^20 collisions (the estimate is 0).
    enum class Track { kLeft, kStopped, kRunaway };
    template <class U, class F>
    Track track(const Ray& ray, double tmax, double sigma_t_max, U&& u, F&& at) const;
    // The part [t0, t1] of [0, tmax] inside the grid's box (ray in the grid's space);
    // false if none.
    bool grid_span(const Ray& ray, double tmax, double* t0, double* t1) const;
    static Color transmittance(const MediumCoefficients& c, double d);
    static Color emission(const MediumCoefficients& c, double d);
    static Sample sample(const MediumCoefficients& c, double tmax, double u_channel,
                         double u_distance);
    MediumCoefficients coeffs(const SampledWavelengths* lambda) const {
        return lambda ? coefficients(lambda) : rgb_;
    }
    std::string name_;
    MediumCoefficients rgb_;
    RgbSpectrum sigma_a_spectrum_, sigma_s_spectrum_, Le_spectrum_;
    HenyeyGreenstein phase_;
    std::shared_ptr<const DensityGrid> grid_;
    MajorantGrid majorants_;
};

template <class U, class F>
Medium::Track Medium::track(const Ray& world_ray, double tmax, double sigma_t_max, U&& u,
                            F&& at) const {
    // In the grid's space, where an affine map keeps the ray's parameter t: distances
    // along it, and so the rates below, stay the world's.
    const Ray ray = grid_->grid_from_world(world_ray);
    double t0, t1;
    if (!grid_span(ray, tmax, &t0, &t1) || !(sigma_t_max > 0)) return Track::kLeft;
    // Cell by cell: tentative collisions at the cell's majorant rate (memoryless, so
    // each cell starts afresh at its entry); empty cells have none.
    MajorantSegments cells(majorants_, ray, t0, t1);
    double ta, tb, bound;
    int steps = 0;
    while (cells.next(&ta, &tb, &bound)) {
        const double maj = sigma_t_max * bound;
        if (!(maj > 0)) continue;
        for (double t = ta;;) {
            if (++steps > 1 << 20) return Track::kRunaway;
            t -= std::log1p(-u()) / maj;
            if (!(t < tb)) break;
            if (!at(t, grid_->at(ray.origin + ray.direction * t), maj))
                return Track::kStopped;
        }
    }
    return Track::kLeft;
}

template <class U>
Medium::Sample Medium::sample_ray(const Ray& ray, double tmax, U&& u, Color* emitted,
                                  const SampledWavelengths* lambda) const {
    const MediumCoefficients c = coeffs(lambda);
    if (!grid_) {
        *emitted = emission(c, tmax);
        double u1 = u(), u2 = u();
        return sample(c, tmax, u1, u2);
    }
    Sample s;
    *emitted = Color(0);
    // Delta tracking: each collision is absorption, scattering or null with
    // probabilities from the channels' mean coefficients, and the throughput carries
    // each channel's ratio to them.
    Track end = track(ray, tmax, c.sigma_t_max, u, [&](double t, double d, double maj) {
        Color sa = c.sigma_a * d, ss = c.sigma_s * d;
        if (!c.Le.is_black()) *emitted += s.weight * sa * c.Le / maj;
        double pa = sa.average() / maj, ps = ss.average() / maj;
        double pn = std::max(0.0, 1 - pa - ps);
        double x = u();
        if (x < pa || x < pa + ps) {
            // Absorbed (the path ends; its emission is counted) or scattered.
            s.weight = x < pa ? Color(0) : s.weight * ss / (maj * ps);
            s.scattered = true;
            s.t = t;
            return false;
        }
        s.weight *= (Color(maj) - sa - ss) / (maj * pn);
        return true;
    });
    return end == Track::kRunaway ? Sample{false, 0, Color(0)} : s;
}

template <class U>
Color Medium::transmittance_ray(const Ray& ray, double tmax, U&& u,
                                const SampledWavelengths* lambda) const {
    const MediumCoefficients c = coeffs(lambda);
    if (!grid_) return transmittance(c, tmax);
    Color tr(1);
    Track end = track(ray, tmax, c.sigma_t_max, u, [&](double, double d, double maj) {
        tr *= Color(1) - c.sigma_t * (d / maj);
        return tr.max_component() >= 1e-6;  // below: 0, biased by at most 1e-6
    });
    return end == Track::kLeft ? tr : Color(0);
}

template <class U>
Color Medium::transmittance_delta(const Ray& ray, double tmax, U&& u,
                                  const SampledWavelengths* lambda) const {
    const MediumCoefficients c = coeffs(lambda);
    if (!grid_) return transmittance(c, tmax);
    Color w(1);
    Track end = track(ray, tmax, c.sigma_t_max, u, [&](double, double d, double maj) {
        Color st = c.sigma_t * d;
        double pt = st.average() / maj;
        if (u() < pt) return false;  // a real collision: not transmitted
        w *= (Color(maj) - st) / (maj * (1 - pt));
        return true;
    });
    return end == Track::kLeft ? w : Color(0);
}

}  // namespace snell
