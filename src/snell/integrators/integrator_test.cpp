// The sample loop every integrator shares: what reaches the film, and what does not.
#include "snell/integrators/integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

#include "snell/render/renderer.h"
#include "test_util.h"

namespace snell {
namespace {

// An integrator whose samples are NaN, infinite or huge in chosen pixels.
class Misbehaving final : public TileIntegrator {
  public:
    using TileIntegrator::TileIntegrator;
    Color li(const Ray& ray, Sampler& sampler, ThreadStats&, AovSample*,
             SampledWavelengths*) const override {
        double u = sampler.get_1d();
        if (ray.direction.x < -0.1) return Color(std::nan(""), 1, 1);
        if (ray.direction.x > 0.1) return u < 0.5 ? Color(kInfinity) : Color(2);
        return Color(u < 0.25 ? 1e6 : 1);
    }
};

TEST(TileIntegrator, NonFiniteSamplesNeverReachTheFilmAndAreCounted) {
    auto scene = test::scene_from(R"(
version: 1
image: {width: 9, height: 3}
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 60}
render: {samples: 64, sampler: independent, clamp: 100}
)");
    ASSERT_TRUE(scene->prepare());
    Misbehaving m(*scene, make_scene_sampler(*scene), make_scene_filter(*scene));
    Film film(9, 3);
    std::atomic<uint64_t> done{0};
    std::vector<ThreadStats> stats;
    m.render(0, 64, &film, &done, &stats);
    uint64_t nonfinite = 0, clamped = 0;
    for (const auto& s : stats) nonfinite += s.nonfinite, clamped += s.clamped;
    Image im = film.image();
    for (int y = 0; y < 3; ++y) {
        // Left: every sample NaN, none in the film (black, no weight).
        EXPECT_EQ(im.at(0, y), Color(0));
        EXPECT_EQ(film.sample_count(0, y), 0u);
        // Right: the infinite half dropped, the finite half averages to 2.
        EXPECT_EQ(im.at(8, y), Color(2));
        EXPECT_LT(film.sample_count(8, y), 64u);
        // Middle: 1e6 clamped to render.clamp's 100 (and counted).
        for (int c = 0; c < 3; ++c) {
            EXPECT_GE(im.at(4, y)[c], 1);
            EXPECT_LE(im.at(4, y)[c], 100);
        }
    }
    EXPECT_GT(nonfinite, 3u * 64u);
    EXPECT_GT(clamped, 0u);
    EXPECT_EQ(done.load(), 9u * 3u * 64u);
}

TEST(Integrators, TheTableNamesEachOnceAndBuildsTheAvailable) {
    std::set<std::string> names;
    for (const IntegratorInfo& i : integrators()) {
        EXPECT_TRUE(names.insert(i.name).second) << i.name;
        EXPECT_EQ(i.available, i.create != nullptr) << i.name;
        EXPECT_EQ(find_integrator(i.name), &i);
        EXPECT_NE(make_sampler(i.sampler, 4, 0, 8), nullptr) << i.name;
    }
    EXPECT_EQ(find_integrator("nonesuch"), nullptr);
    EXPECT_EQ(integrator_list(), "whitted, distributed, path, volpath, bdpt, sppm");
}

// A plane under a square grid of n x n small emitting spheres `spacing` apart, five
// units above it (and above the camera, out of its view), of equal total power for
// every n.
std::string lights_scene(int n, double spacing, const char* sampler) {
    std::ostringstream o;
    o << "version: 1\nimage: {width: 12, height: 12}\n"
      << "camera: {position: [0.3, 4, 0.2], look_at: [0.3, 0, 0.2], up: [0, 0, -1], fov: "
         "40}\n"
      << "render: {integrator: path, max_depth: 0, samples: SPP, light_sampler: "
      << sampler
      << "}\nobjects:\n  - {type: plane, material: {type: diffuse, reflectance: 0.5}}\n";
    double emission = 2e4 / (n * n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            o << "  - {type: sphere, center: [" << (i - (n - 1) / 2.0) * spacing
              << ", 5, " << (j - (n - 1) / 2.0) * spacing
              << "], radius: 0.05, material: {type: diffuse, "
              << "reflectance: 0, emission: " << emission << "}}\n";
    return o.str();
}

double rmse(const Image& a, const Image& b) {
    double e = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        e += sqr(a.pixels[i].average() - b.pixels[i].average());
    return std::sqrt(e / a.pixels.size());
}

Image render_spp(std::string yaml, int spp) {
    yaml.replace(yaml.find("SPP"), 3, std::to_string(spp));
    auto scene = test::scene_from(yaml);
    return test::render_scene(*scene);
}

TEST(LightSampling, TheBvhFindsTheFewLightsThatMatterAmongTenThousand) {
    // Four lights five apart, or ten thousand one apart, of the same total power: what
    // lights the patch below the camera is the few nearest; the light BVH finds them
    // among ten thousand, while choosing in proportion to power spends nearly every
    // sample far away.
    auto relative_rmse = [](const std::string& yaml, int spp, const Image& ref) {
        Image im = render_spp(yaml, spp);
        double mean = 0;
        for (const Color& c : ref.pixels) mean += c.average();
        mean /= ref.pixels.size();
        return rmse(im, ref) / mean;
    };
    std::string few = lights_scene(2, 5, "bvh"), many = lights_scene(100, 1, "bvh");
    std::string many_power = lights_scene(100, 1, "power");
    Image ref_few = render_spp(few, 1024), ref_many = render_spp(many, 256);
    double e_few = relative_rmse(few, 4, ref_few);
    double e_many = relative_rmse(many, 4, ref_many);
    double e_power = relative_rmse(many_power, 4, ref_many);
    std::printf("relative rmse: 4 lights %g, 10000 lights %g, 10000 by power %g\n", e_few,
                e_many, e_power);
    // Measured: 0.0068, 0.091 and 1.31. Ten thousand lights cost the BVH an error about
    // 13 times the four's (the tree's estimates for large nodes are coarse), and power
    // sampling over 14 times the BVH's.
    EXPECT_LT(e_many, 0.12);
    EXPECT_LT(e_few, 0.01);
    EXPECT_GT(e_power, 8 * e_many);
}

}  // namespace
}  // namespace snell
