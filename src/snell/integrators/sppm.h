// Stochastic progressive photon mapping (Hachisuka and Jensen 2009) as pbrt-v3's
// SPPMIntegrator does it. Each iteration (one per sample of render.samples) traces a
// path from the camera through each pixel, gathering emission and direct light and
// continuing through specular surfaces, to its first non-specular point: the pixel's
// visible point. Then photons leave the lights (chosen by power), and every photon
// that lands within a visible point's radius adds its flux through that point's BSDF.
// After the iteration each pixel's radius shrinks (alpha = 2/3), so the estimate's bias
// goes to zero as iterations add up. Caustics seen directly or through glass (paths
// bdpt cannot connect) come out sharp.
//
// Deterministic: photon j of iteration i draws its numbers from (seed, i, j), and the
// flux lands in fixed-point sums, so the image is the same on any thread count. The
// iterations depend on each other (the radii), so they run in order: a render in
// passes (a time limit, checkpoints) continues the same state pass after pass, and a
// checkpoint holds it (state(): per pixel the radius, the photon count and the two
// sums), so a resumed render ends bit for bit where an uninterrupted one does. Each
// pass replaces the film with the estimate so far. Not under MPI: every photon may
// land in any pixel.
#pragma once

#include <memory>

#include "snell/integrators/transport.h"
#include "snell/lights/light_sampler.h"

namespace snell {

class SppmIntegrator final : public TransportIntegrator {
  public:
    SppmIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                   std::unique_ptr<Filter> filter);
    void render(uint64_t first, uint64_t end, Film* film, std::atomic<uint64_t>* done,
                std::vector<ThreadStats>* stats) override;
    ~SppmIntegrator() override;
    std::string state() const override;
    bool restore(const std::string& bytes, uint64_t next_sample) override;
    // Not used: render() runs its own passes.
    Color li(const Ray&, Sampler&, ThreadStats&, AovSample*,
             SampledWavelengths*) const override {
        return {};
    }

    double initial_radius() const { return radius0_; }
    uint64_t photons_per_iteration() const { return photons_; }

  private:
    std::unique_ptr<LightSampler> lights_;
    double radius0_;
    uint64_t photons_;
    struct State;                   // every pixel's state between iterations
    std::unique_ptr<State> state_;  // after the last render() or restore()
};

}  // namespace snell
