// Renders a prepared scene: 16x16 tiles on every core (oneTBB), each pixel from its own
// seeded random stream, so the image is bit-identical for any thread count.
#pragma once

#include <functional>

#include "snell/image/film.h"
#include "snell/integrators/whitted.h"
#include "snell/scene/scene.h"

namespace snell {

struct RenderStats {
    RayCounts rays;
    double render_seconds = 0;
    double build_seconds = 0;
    int threads = 1;
};

// Called from the calling thread about five times a second with the fraction done.
using ProgressFn = std::function<void(double fraction, double elapsed_seconds)>;

// Names of the available integrators.
bool integrator_known(const std::string& name);

// The scene must be prepared. Throws std::invalid_argument for an unknown integrator.
Film render(const Scene& scene, RenderStats* stats = nullptr,
            const ProgressFn& progress = {});

}  // namespace snell
