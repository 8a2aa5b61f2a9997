#include "snell/media/cloud.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "snell/shading/noise.h"

namespace snell {

namespace {

// The noise's gradient by forward differences of 0.01 (pbrt-v4's DNoise).
Vector3 noise_gradient(const Point3& p) {
    const double delta = 0.01;
    double n = perlin_noise(p);
    return Vector3(perlin_noise(p + Vector3(delta, 0, 0)) - n,
                   perlin_noise(p + Vector3(0, delta, 0)) - n,
                   perlin_noise(p + Vector3(0, 0, delta)) - n) /
           delta;
}

}  // namespace

double cloud_density(const Point3& p, const CloudParams& c) {
    Point3 pp(p.x * c.frequency, p.y * c.frequency, p.z * c.frequency);
    if (c.wispiness > 0) {
        // Two octaves of displacement along the gradient.
        double omega = 0.05 * c.wispiness, lambda = 10;
        for (int i = 0; i < 2; ++i) {
            pp =
                pp + noise_gradient(Point3(pp.x * lambda, pp.y * lambda, pp.z * lambda)) *
                         omega;
            omega *= 0.5;
            lambda *= 1.99;
        }
    }
    // Five octaves of noise, each at 1.99 times the frequency and half the weight.
    double d = 0, omega = 0.5, lambda = 1;
    for (int i = 0; i < 5; ++i) {
        d += omega * perlin_noise(Point3(pp.x * lambda, pp.y * lambda, pp.z * lambda));
        omega *= 0.5;
        lambda *= 1.99;
    }
    // The noise's sum scaled by (1 - y) (pbrt-v4's fall-off with height; past y = 1 the
    // factor turns negative and so keeps the noise's negative parts), and filled below
    // y = 0.5, solid below y = 0.
    d = std::clamp((1 - p.y) * 4.5 * c.density * d, 0.0, 1.0);
    d += 2 * std::max(0.0, 0.5 - p.y);
    return std::clamp(d, 0.0, 1.0);
}

DensityGrid cloud_grid(const CloudParams& c, const Bounds3& box,
                       const Transform& world_from_cloud, int nx, int ny, int nz) {
    DensityGrid g;
    g.nx = nx, g.ny = ny, g.nz = nz;
    g.box = box;
    g.grid_from_world = world_from_cloud.inverse();
    g.values.resize(size_t(nx) * ny * nz);
    auto coord = [](double lo, double hi, int i, int n) {
        return n > 1 ? lo + (hi - lo) * i / (n - 1) : 0.5 * (lo + hi);
    };
    // Each point's value is its own: any split over threads gives the same grid.
    tbb::parallel_for(0, nz, [&](int z) {
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x)
                g.values[(size_t(z) * ny + y) * nx + x] =
                    float(cloud_density(Point3(coord(box.lo.x, box.hi.x, x, nx),
                                               coord(box.lo.y, box.hi.y, y, ny),
                                               coord(box.lo.z, box.hi.z, z, nz)),
                                        c));
    });
    g.max_value =
        g.values.empty() ? 0 : *std::max_element(g.values.begin(), g.values.end());
    return g;
}

}  // namespace snell
