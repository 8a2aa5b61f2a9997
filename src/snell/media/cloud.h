// pbrt-v4's procedural cloud medium (its CloudMedium): a density from sums of Perlin
// noise over the medium's own space, made wispy by displacing the lookup point along the
// noise's gradient, solid below y = 0 and shaped by the noise above (its box, by
// default the unit cube, bounds it). snell bakes
// it into a DensityGrid over the medium's box, at a resolution the scene chooses, and
// renders it as a grid medium (pbrt-v4 evaluates the noise at every collision: the
// baked grid loses what is finer than its spacing).
#pragma once

#include "snell/math/bounds.h"
#include "snell/math/transform.h"
#include "snell/media/medium.h"

namespace snell {

struct CloudParams {
    double density = 1;    // scales the noise's contribution
    double wispiness = 1;  // how far the lookup point is displaced (0: none)
    double frequency = 5;  // the noise's base frequency per unit length
};

// The cloud's density in [0, 1] at p (the medium's space), as pbrt-v4 computes it.
double cloud_density(const Point3& p, const CloudParams& c);

// The density at the points of an nx x ny x nz grid spanning `box` (the cloud's space)
// corner to corner, the grid placed in the world by `world_from_cloud` (any affine map).
DensityGrid cloud_grid(const CloudParams& c, const Bounds3& box,
                       const Transform& world_from_cloud, int nx, int ny, int nz);

}  // namespace snell
