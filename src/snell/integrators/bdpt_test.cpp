// Bidirectional path tracing: what it estimates (the same as `path` wherever `path` can
// find the light; more where only light paths can: caustics from point lights), each
// strategy alone, the rays it traces from lights and toward the camera, and the film's
// splats (exact in any order: the same image on any thread count and for any split).
#include "snell/integrators/bdpt.h"

#include <gtest/gtest.h>

#include <cmath>

#include "snell/lights/light.h"
#include "snell/render/renderer.h"
#include "snell/sampling/warp.h"
#include "test_util.h"

namespace snell {
namespace {

// A closed box (diffuse, coloured walls) lit by a square lamp under its ceiling, seen
// from outside through its open front; no lamp is directly visible.
std::string box_scene(const std::string& integrator, int spp, int depth,
                      const std::string& extra = "") {
    return "version: 1\nimage: {width: 20, height: 20}\n"
           "camera: {position: [0, 1, 3.4], look_at: [0, 1, 0], fov: 40}\n"
           "render: {integrator: " +
           integrator + ", samples: " + std::to_string(spp) +
           ", max_depth: " + std::to_string(depth) + R"(}
materials:
  white: {type: diffuse, reflectance: 0.7}
  red: {type: diffuse, reflectance: [0.7, 0.1, 0.1]}
  lamp: {type: diffuse, reflectance: 0, emission: [6, 6, 6]}
objects:
  - {type: mesh, material: white, positions: [[-1,0,-1],[1,0,-1],[1,0,1],[-1,0,1]], indices: [[0,3,2,1]]}
  - {type: mesh, material: white, positions: [[-1,2,-1],[1,2,-1],[1,2,1],[-1,2,1]], indices: [[0,1,2,3]]}
  - {type: mesh, material: white, positions: [[-1,0,-1],[1,0,-1],[1,2,-1],[-1,2,-1]], indices: [[0,1,2,3]]}
  - {type: mesh, material: red, positions: [[-1,0,-1],[-1,0,1],[-1,2,1],[-1,2,-1]], indices: [[0,3,2,1]]}
  - {type: sphere, center: [0.4, 0.4, -0.2], radius: 0.4, material: white}
  - {type: mesh, material: lamp, positions: [[-0.3,1.98,-0.3],[0.3,1.98,-0.3],[0.3,1.98,0.3],[-0.3,1.98,0.3]], indices: [[0,1,2,3]]}
)" + extra;
}

Color mean(const Image& im) {
    Color m;
    for (const Color& c : im.pixels) m += c;
    return m / double(im.pixels.size());
}

void expect_close(const Color& a, const Color& b, double rel, const char* what) {
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(a[c], b[c], rel * std::max(a[c], 1e-6)) << what << " channel " << c;
}

TEST(Bdpt, ConvergesToWhatPathTracingFindsOnADiffuseScene) {
    Color path = mean(test::render_text(box_scene("path", 1024, 4)));
    Color bdpt = mean(test::render_text(box_scene("bdpt", 256, 4)));
    expect_close(path, bdpt, 0.01, "mean");
    EXPECT_GT(bdpt.r, 0.05);
}

TEST(Bdpt, EveryStrategyAloneEstimatesTheSameLight) {
    // Depth 0 (direct light, paths of two segments after the camera hit): the camera
    // path hitting the lamp (0, 3), next-event estimation (1, 2) and light tracing
    // (2, 1) each see all of it; unweighted, each is unbiased on its own.
    auto render_only = [](int s, int t) {
        auto scene = test::scene_from(box_scene("bdpt", 512, 0));
        scene->options.threads = 2;
        EXPECT_TRUE(scene->prepare());
        auto sampler = make_scene_sampler(*scene);
        BdptIntegrator bdpt(*scene, std::move(sampler), make_scene_filter(*scene));
        bdpt.only_strategy(s, t);
        Film film(20, 20);
        std::atomic<uint64_t> done{0};
        std::vector<ThreadStats> stats;
        bdpt.render(0, 512, &film, &done, &stats);
        return mean(film.image());
    };
    Color nee = render_only(1, 2), hit = render_only(0, 3), splat = render_only(2, 1);
    expect_close(nee, hit, 0.03, "(0, 3) against (1, 2)");
    expect_close(nee, splat, 0.03, "(2, 1) against (1, 2)");
    // With the lamp seen directly (0, 2), path tracing's direct light.
    Color path = mean(test::render_text(box_scene("path", 1024, 0)));
    expect_close(path, nee + render_only(0, 2), 0.01, "(1, 2) + (0, 2) against path");
}

TEST(Bdpt, LightTracingInACropWindowStandsForTheWholeImage) {
    // Light tracing (2, 1) and next-event estimation (1, 2) agree inside a crop window
    // too: its light paths, traced from its own pixels only, are weighted for the
    // whole image's, whose camera importance the splats carry.
    auto render_only = [](int s, int t) {
        std::string text = box_scene("bdpt", 1024, 0);
        const std::string image = "image: {width: 20, height: 20}";
        text.replace(text.find(image), image.size(),
                     "image: {width: 20, height: 20, crop_pixels: [4, 16, 2, 12]}");
        auto scene = test::scene_from(text);
        scene->options.threads = 2;
        EXPECT_TRUE(scene->prepare());
        EXPECT_EQ(scene->options.width, 12);
        EXPECT_EQ(scene->options.height, 10);
        BdptIntegrator bdpt(*scene, make_scene_sampler(*scene),
                            make_scene_filter(*scene));
        bdpt.only_strategy(s, t);
        Film film(scene->options.width, scene->options.height);
        std::atomic<uint64_t> done{0};
        std::vector<ThreadStats> stats;
        bdpt.render(0, 1024, &film, &done, &stats);
        return mean(film.image());
    };
    expect_close(render_only(1, 2), render_only(2, 1), 0.03, "(2, 1) against (1, 2)");
}

TEST(Bdpt, InfiniteAndDeltaLightsAgreeWithPathTracing) {
    // An environment, a directional light and a spot with an inner cone, over an
    // unbounded plane (points past the environment's disk) and a rough metal ball.
    std::string scene = R"(version: 1
image: {width: 16, height: 16}
camera: {position: [0, 1, 5], look_at: [0, 0.5, 0], fov: 40}
render: {samples: 512, max_depth: 3}
lights:
  - {type: environment, color: [0.5, 0.6, 0.8]}
  - {type: directional, direction: [-1, -2, -1], color: [1, 0.9, 0.7], intensity: 2}
  - {type: spot, position: [1, 3, 1], direction: [-1, -3, -1], angle: 30, inner_angle: 20, intensity: 10}
objects:
  - {type: plane, material: {type: diffuse, reflectance: 0.6}}
  - {type: sphere, center: [0, 0.5, 0], radius: 0.5, material: {type: conductor, metal: Au, roughness: 0.3}}
)";
    auto with = [&](const char* integrator) {
        auto s = test::scene_from(scene);
        s->options.integrator = integrator;
        return mean(test::render_scene(*s));
    };
    expect_close(with("path"), with("bdpt"), 0.01, "mean");
}

TEST(Bdpt, FindsTheCausticOfAPointLightThatPathTracingCannot) {
    // A glass ball on a floor, lit from the side by a point light: the ball focuses the
    // light onto the floor beyond it. No path from the camera can reach a point light
    // through glass, so path tracing leaves the floor there in the ball's shadow; bdpt
    // traces the light through the ball to the floor and on to the camera.
    std::string scene = R"(version: 1
image: {width: 24, height: 16}
camera: {position: [3, 2.2, 0], look_at: [0.4, 0, 0], up: [0, 1, 0], fov: 40}
render: {samples: 64, max_depth: 6}
lights: [{type: point, position: [-1.6, 3, 0], intensity: 10}]
objects:
  - {type: mesh, positions: [[-4,0,-4],[4,0,-4],[4,0,4],[-4,0,4]], indices: [[0,3,2,1]], material: {type: diffuse, reflectance: 0.8}}
  - {type: sphere, center: [0, 0.6, 0], radius: 0.5, material: {type: dielectric, ior: 1.5}}
)";
    auto with = [&](const char* integrator) {
        auto s = test::scene_from(scene);
        s->options.integrator = integrator;
        return test::render_scene(*s);
    };
    Image path = with("path"), bdpt = with("bdpt");
    double brightest_path = 0, brightest_bdpt = 0;
    for (size_t i = 0; i < path.pixels.size(); ++i) {
        brightest_path = std::max(brightest_path, path.pixels[i].average());
        brightest_bdpt = std::max(brightest_bdpt, bdpt.pixels[i].average());
    }
    // Where both see the floor lit directly (the near corner), they agree.
    double open_path = path.at(0, 15).average(), open_bdpt = bdpt.at(0, 15).average();
    EXPECT_NEAR(open_path, open_bdpt, 0.1 * open_path);
    // The focus outshines the directly lit floor several times over; path tracing has
    // nothing brighter than the directly lit floor nearest the light.
    EXPECT_GT(brightest_bdpt, 3 * brightest_path);
    EXPECT_GT(mean(bdpt).average(), 1.02 * mean(path).average());
    // Regularized path tracing (pbrt-v4's regularize): after the floor's diffuse bounce
    // the glass is rough enough for next-event estimation through it, so it finds a
    // blurred caustic, most of the light bdpt finds there, at the price of a bias.
    auto regularized = test::scene_from(scene);
    regularized->options.integrator = "path";
    regularized->options.regularize = true;
    Image reg = test::render_scene(*regularized);
    double gained = mean(reg).average() - mean(path).average();
    double caustic = mean(bdpt).average() - mean(path).average();
    EXPECT_GT(gained, 0.5 * caustic);
    EXPECT_LT(gained, 1.5 * caustic);
}

TEST(Bdpt, TheSameImageOnAnyThreadCountAndForAnySplitOfTheSamples) {
    auto scene = test::scene_from(box_scene("bdpt", 16, 3));
    scene->options.threads = 1;
    ASSERT_TRUE(scene->prepare());
    RenderRequest all;
    Film one = render_film(*scene, all);
    scene->options.threads = 2;
    Film two = render_film(*scene, all);
    EXPECT_TRUE(one == two);
    RenderRequest a, b;
    a.end_sample = 5;
    b.first_sample = 5;
    Film first = render_film(*scene, a), rest = render_film(*scene, b);
    first.merge(rest);
    EXPECT_TRUE(first == one);
    EXPECT_TRUE(one.has_splats());
    // The splats survive a round trip through the film's bytes (checkpoints).
    std::string bytes;
    one.append_sums(&bytes);
    EXPECT_EQ(bytes.size(), one.stored_bytes());
    Film back(one.width(), one.height());
    ASSERT_TRUE(back.read_sums(reinterpret_cast<const unsigned char*>(bytes.data()),
                               bytes.size()));
    EXPECT_TRUE(back == one);
}

TEST(Bdpt, RaysFromLightsCarryTheirPowerAndMatchTheirDensities) {
    // E[L cos / (pdf_pos pdf_dir)] over sample_le is the light's power; pdf_le gives the
    // densities sample_le reports.
    auto scene = test::scene_from(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
render: {integrator: path}
lights:
  - {type: point, position: [0, 1, 0], intensity: 2}
  - {type: spot, position: [0, 1, 0], direction: [0, -1, 0], angle: 40, inner_angle: 15, intensity: 3}
  - {type: spot, position: [0, 1, 0], direction: [1, -1, 0], angle: 25, falloff: 4, intensity: 3}
  - {type: environment, color: [0.5, 1, 2]}
objects:
  - {type: sphere, radius: 0.5, transform: [{scale: [1, 2, 1]}], material: {type: diffuse, emission: [1, 2, 3]}}
  - {type: mesh, positions: [[1,0,0],[2,0,0],[2,1,0]], indices: [[0,1,2]], material: {type: diffuse, emission: 1, two_sided: true}}
)");
    ASSERT_TRUE(scene->prepare());
    Rng rng(7);
    int checked = 0;
    for (const Light* l : scene->transport_lights()) {
        Color sum;
        const int n = 200000;
        for (int i = 0; i < n; ++i) {
            Point2 u1{rng.uniform(), rng.uniform()}, u2{rng.uniform(), rng.uniform()};
            auto s = l->sample_le(u1, u2, 0);
            if (!s) continue;
            double cos = s->ng.x == 0 && s->ng.y == 0 && s->ng.z == 0
                             ? 1
                             : absdot(s->n, s->ray.direction);
            sum += s->L * (cos / (s->pdf_pos * s->pdf_dir));
            if (i % 1000 == 0) {
                IsectPoint at;
                at.point = s->ray.origin;
                at.normal = s->n;
                at.geometric_normal = s->ng;
                double pos, dir;
                bool area = l->type() == LightType::kArea;
                l->pdf_le(s->ray.origin, s->ray.direction, area ? &at : nullptr, &pos,
                          &dir);
                if (l->type() != LightType::kDeltaPosition) {
                    EXPECT_NEAR(pos, s->pdf_pos, 1e-6 * s->pdf_pos);
                }
                EXPECT_NEAR(dir, s->pdf_dir, 1e-6 * s->pdf_dir);
            }
        }
        Color power = l->power(), estimate = sum / double(n);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(estimate[c], power[c], 0.02 * power[c]) << "light " << checked;
        ++checked;
    }
    EXPECT_GE(checked, 5);
}

TEST(Bdpt, NearClippingHidesWhatIsNearerFromLightPathsToo) {
    // The floor's near half lies inside the clipping sphere: camera paths never see it,
    // and light tracing (its splats) must not either.
    std::string scene = R"(version: 1
image: {width: 16, height: 16}
camera: {position: [0, 1, 1.5], look_at: [0, 0, 0], fov: 70, near: 1.8}
render: {integrator: bdpt, samples: 128, max_depth: 0}
lights: [{type: point, position: [0, 2, 0], intensity: 4}]
objects:
  - {type: mesh, positions: [[-3,0,-3],[3,0,-3],[3,0,3],[-3,0,3]], indices: [[0,3,2,1]], material: {type: diffuse, reflectance: 0.8}}
)";
    auto s = test::scene_from(scene);
    Image bdpt = test::render_scene(*s);
    s->options.integrator = "path";
    Image path = test::render_scene(*s);
    expect_close(mean(path), mean(bdpt), 0.02, "mean");
}

TEST(Bdpt, TheCameraSeesThePointsItsImportanceSaysItSees) {
    // sample_wi from a point gives the pixel whose camera ray passes through it, with
    // We and its density as pdf_we reports them.
    for (double aperture : {0.0, 0.3}) {
        CameraDesc d;
        d.position = {0.2, 1, 4};
        d.look_at = {0, 0.5, 0};
        d.fov = 50;
        d.aperture = aperture;
        Camera cam(d, 40, 30);
        Rng rng(3);
        int seen = 0;
        for (int i = 0; i < 200; ++i) {
            Point3 ref{rng.uniform() * 4 - 2, rng.uniform() * 3 - 1,
                       rng.uniform() * 2 - 1};
            auto s = cam.sample_wi(ref, {rng.uniform(), rng.uniform()});
            if (!s) continue;
            ++seen;
            double pos, dir;
            cam.pdf_we(s->p_lens, -s->wi, &pos, &dir);
            double c = absdot(s->wi, cam.n());
            // The solid-angle density at ref is the area density over the lens times
            // d^2 / cos.
            EXPECT_NEAR(s->pdf, pos * length_squared(s->p_lens - ref) / c, 1e-9 * s->pdf);
            // For the pinhole: the camera ray through that pixel position reaches ref.
            if (aperture == 0) {
                Ray r = cam.generate(s->x, s->y);
                Vector3 to = normalize(ref - r.origin);
                EXPECT_NEAR(dot(to, r.direction), 1, 1e-9);
            }
            // We integrates to 1 over the window: We = pdf_dir / (cos A_lens).
            EXPECT_NEAR(s->We * c * (aperture > 0 ? kPi * aperture * aperture / 4 : 1),
                        dir, 1e-9 * dir);
        }
        EXPECT_GT(seen, 20);
    }
}

}  // namespace
}  // namespace snell
