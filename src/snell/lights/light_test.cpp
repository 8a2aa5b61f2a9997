// Lights checked as BSDFs are: the directions sample_li draws against pdf_li (found, for
// emitting surfaces, by tracing the direction to the surface it reaches), over the
// sphere of directions at a receiving point; and the light samplers' probabilities.
#include "snell/lights/light.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "snell/lights/light_sampler.h"
#include "snell/math/random.h"
#include "snell/sampling/warp.h"
#include "test_util.h"

namespace snell {
namespace {

constexpr int kNt = 16, kNp = 32;
int cell(const Vector3& w) {
    double c = std::clamp(w.z, -1.0, 1.0);
    int t = std::min(kNt - 1, static_cast<int>((c + 1) / 2 * kNt));
    double phi = std::atan2(w.y, w.x) + kPi;
    int p = std::min(kNp - 1, static_cast<int>(phi / (2 * kPi) * kNp));
    return t * kNp + p;
}

// The density of `light` choosing direction wi at ctx, as an integrator finds it.
double pdf_along(const Scene& scene, const Light& light, const LightSampleContext& ctx,
                 const Vector3& wi) {
    if (light.type() == LightType::kInfinite) return light.pdf_li(ctx, wi, nullptr);
    Ray r(ctx.p, wi);
    ShapeHit hit;
    if (!scene.intersect(r, 0, kInfinity, &hit)) return 0;
    if (scene.area_light(hit) != &light) return 0;
    IsectPoint isect;
    scene.fill(r, hit, &isect);
    return light.pdf_li(ctx, wi, &isect);
}

void chi_square(const Scene& scene, const Light& light, const Point3& p, double alpha) {
    LightSampleContext ctx{p, Normal3()};
    const int n = 100000;
    Rng rng(23);
    std::vector<double> observed(kNt * kNp, 0), expected(kNt * kNp, 0);
    for (int i = 0; i < n; ++i) {
        auto s = light.sample_li(ctx, {rng.uniform(), rng.uniform()});
        if (!s) continue;
        // A point the light's own surface hides from ctx (the far side of a box) is a
        // sample the shadow ray rejects; the integrators weigh what they see by pdf_li
        // at the surface a ray reaches, so that is the density the visible samples
        // must follow.
        if (light.type() != LightType::kInfinite) {
            ShapeHit hit;
            Ray r(ctx.p, s->wi);
            if (!scene.intersect(r, 0, kInfinity, &hit) ||
                std::abs(hit.t - s->distance) > 1e-7 * s->distance)
                continue;
            // At grazing incidence a curved surface's two crossings come within that
            // tolerance of each other, and the one found may not be the one sampled:
            // a set of directions of measure almost zero, left out.
            IsectPoint at;
            scene.fill(r, hit, &at);
            if (absdot(at.geometric_normal, s->wi) < 1e-4) continue;
        }
        observed[cell(s->wi)] += 1;
        // The sample's density is the one pdf_li reports for its direction.
        double q = pdf_along(scene, light, ctx, s->wi);
        ASSERT_NEAR(s->pdf, q, 1e-6 * q) << "direction " << s->wi.x << " " << s->wi.y;
    }
    auto integrate = [&](int t, int ph, int k) {
        double sum = 0;
        for (int a = 0; a < k; ++a)
            for (int b = 0; b < k; ++b) {
                double cz = -1 + 2 * (t + (a + 0.5) / k) / kNt;
                double phi = 2 * kPi * (ph + (b + 0.5) / k) / kNp - kPi;
                double sz = safe_sqrt(1 - cz * cz);
                sum += pdf_along(scene, light, ctx,
                                 {sz * std::cos(phi), sz * std::sin(phi), cz});
            }
        return sum / (k * k) * (2.0 / kNt) * (2 * kPi / kNp) * n;
    };
    for (int t = 0; t < kNt; ++t)
        for (int ph = 0; ph < kNp; ++ph) expected[t * kNp + ph] = integrate(t, ph, 16);
    // Cells at the silhouette's edge, where 16x16 midpoints may miss a sliver: again,
    // finer.
    std::vector<double> coarse = expected;
    for (int t = 0; t < kNt; ++t)
        for (int ph = 0; ph < kNp; ++ph) {
            bool edge = false;
            for (int dt = -1; dt <= 1; ++dt)
                for (int dp = -1; dp <= 1; ++dp) {
                    int tt = t + dt, pp = (ph + dp + kNp) % kNp;
                    if (tt >= 0 && tt < kNt &&
                        (coarse[tt * kNp + pp] > 0) != (coarse[t * kNp + ph] > 0))
                        edge = true;
                }
            if (edge) expected[t * kNp + ph] = integrate(t, ph, 96);
        }
    EXPECT_GT(test::chi_square_p(observed, expected), alpha);
}

std::unique_ptr<Scene> emitter_scene(const std::string& objects) {
    auto scene = test::scene_from(
        "version: 1\nimage: {width: 4, height: 4}\n"
        "camera: {position: [0, 0, 9], look_at: [0, 0, 0]}\n"
        "render: {integrator: path}\n"
        "materials: {glow: {type: diffuse, reflectance: 0, emission: 1, two_sided: "
        "true}}\n"
        "objects:\n" +
        objects);
    EXPECT_TRUE(scene->prepare());
    return scene;
}

TEST(Lights, EmittingShapesSampleDirectionsByTheirDensity) {
    const char* shapes[] = {
        "  - {type: sphere, center: [0.5, 0.3, -0.2], radius: 0.8, material: glow}\n",
        // Non-uniformly scaled: an ellipsoid, sampled by area through the transform.
        "  - {type: sphere, material: glow, transform: [{scale: [1.4, 0.5, 0.8]}, "
        "{rotate: {axis: [1, 1, 0], angle: 30}}, {translate: [0, 0.5, 0]}]}\n",
        "  - {type: rectangle, corner: [-1, 1, -1], u: [2, 0, 0.5], v: [0, 0.3, 1.5], "
        "material: glow}\n",
        "  - {type: disk, radius: 1.2, material: glow, transform: [{rotate_x: 40}, "
        "{translate: [0, 1, 0]}]}\n",
        // Cut quadrics: sampled over the part kept, by area.
        "  - {type: sphere, radius: 0.9, y_min: -0.3, y_max: 0.6, phi_max: 250, "
        "material: glow, transform: [{rotate_x: 30}, {translate: [0, 0.8, 0]}]}\n",
        "  - {type: disk, radius: 1.2, inner_radius: 0.5, phi_max: 200, material: glow, "
        "transform: [{rotate_x: 40}, {translate: [0, 1, 0]}]}\n",
        "  - {type: cylinder, radius: 0.6, height: 1.2, material: glow, transform: "
        "[{rotate_z: 70}, {translate: [0.6, 0.5, 0]}]}\n",
        "  - {type: cylinder, radius: 0.6, height: 1.2, capped: false, phi_max: 270, "
        "material: glow, transform: [{rotate_x: 20}, {translate: [0, 0.4, 0]}]}\n",
        "  - {type: box, min: [-0.5, 0.5, -0.3], max: [0.7, 1.1, 0.4], material: glow, "
        "transform: [{rotate_y: 25}]}\n",
        "  - {type: triangle, vertices: [[-1, 1, 0], [1, 1.2, -0.5], [0, 2, 1]], "
        "material: glow}\n",
        // Inside instances: a uniformly scaled group, then a sheared one.
        "  - {type: group, transform: [{scale: 0.6}, {rotate_z: 30}, {translate: [0, 1, "
        "0]}], children: [{type: sphere, center: [0.3, 0, 0], material: glow}]}\n",
        "  - {type: group, transform: [{scale: [1, 0.4, 2]}, {rotate_z: 30}, {translate: "
        "[0, 1, 0]}], children: [{type: disk, material: glow, transform: [{rotate_x: "
        "20}]}]}\n",
    };
    for (const char* s : shapes) {
        SCOPED_TRACE(s);
        auto scene = emitter_scene(s);
        ASSERT_EQ(scene->transport_lights().size(), 1u);
        chi_square(*scene, *scene->transport_lights()[0], {0.1, -1.5, 0.3}, 1e-3);
    }
}

TEST(Lights, AnEnvironmentMapIsSampledByItsDensity) {
    auto image = std::make_shared<Image>(24, 12);
    Rng rng(5);
    for (Color& c : image->pixels) c = Color(rng.uniform() * 0.2);
    image->at(17, 3) = Color(40, 30, 20);  // a sun
    image->at(4, 8) = Color(5);
    EnvironmentLight env(Color(1), image, 30);
    env.preprocess(Bounds3(Point3(-1, -1, -1), Point3(1, 1, 1)));
    auto scene = emitter_scene("  - {type: sphere, center: [0, 50, 0], radius: 0.01}\n");
    chi_square(*scene, env, {0, 0, 0}, 1e-3);
    // The map's centre is straight down -z.
    EnvironmentLight plain(Color(1), image, 0);
    Ray r(Point3(0, 0, 0), Vector3(0, 0, -1));
    Color c = plain.Le(r);
    Color centre =
        (image->at(11, 5) + image->at(12, 5) + image->at(11, 6) + image->at(12, 6)) *
        0.25;
    EXPECT_NEAR(c.r, centre.r, 1e-12);
}

// pbrt-v4's equal-area map: the square and the sphere are each other's inverse, equal
// areas of the square cover equal solid angles (a cap holds its share of uniform
// points), and an environment in that mapping, turned by a rotation with a reflection,
// is sampled by its density and sees its texels where they point.
TEST(Lights, EqualAreaMapsAndTheirEnvironments) {
    Rng rng(8);
    int in_cap = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        Point2 p{rng.uniform(), rng.uniform()};
        Vector3 d = equal_area_square_to_sphere(p);
        ASSERT_NEAR(length(d), 1, 1e-12);
        Point2 q = equal_area_sphere_to_square(d);
        ASSERT_NEAR(q.x, p.x, 1e-9);
        ASSERT_NEAR(q.y, p.y, 1e-9);
        in_cap += d.z > 0.6 || (d.x > 0.8);
    }
    // The union of two caps: z > 0.6 (area 0.2 of the sphere) and x > 0.8 (0.1), whose
    // overlap x > 0.8 and z > 0.6 is empty.
    EXPECT_NEAR(double(in_cap) / n, 0.3, 0.005);
    EXPECT_NEAR(equal_area_square_to_sphere({0.5, 0.5}).z, 1, 1e-12);
    EXPECT_NEAR(equal_area_square_to_sphere({0, 0}).z, -1, 1e-12);
    auto image = std::make_shared<Image>(16, 16);
    for (Color& c : image->pixels) c = Color(rng.uniform() * 0.3);
    image->at(11, 4) = Color(30, 20, 10);  // a sun
    image->at(2, 13) = Color(-1);          // a negative texel: dark, never sampled
    Transform xf =
        Transform::rotate(35, normalize(Vector3(1, 2, 0.5))) * Transform::scale(-2, 2, 2);
    EnvironmentLight env(Color(1), image, xf, EnvMapping::kEqualArea);
    env.preprocess(Bounds3(Point3(-1, -1, -1), Point3(1, 1, 1)));
    auto scene = emitter_scene("  - {type: sphere, center: [0, 50, 0], radius: 0.01}\n");
    chi_square(*scene, env, {0, 0, 0}, 1e-3);
    for (auto [x, y] : {std::pair{11, 4}, std::pair{0, 0}, std::pair{7, 9}}) {
        Vector3 local = equal_area_square_to_sphere({(x + 0.5) / 16, (y + 0.5) / 16});
        Color c = env.Le(Ray(Point3(0, 0, 0), normalize(xf(local))));
        EXPECT_EQ(c, image->at(x, y)) << x << " " << y;
    }
    Vector3 dark = normalize(xf(equal_area_square_to_sphere({2.5 / 16, 13.5 / 16})));
    EXPECT_EQ(env.Le(Ray(Point3(0, 0, 0), dark)), Color(0));
    EXPECT_EQ(env.pdf_li(LightSampleContext{}, dark, nullptr), 0);
}

TEST(Lights, SampledRadianceIsWhatARayToThatPointSees) {
    auto scene = emitter_scene(
        "  - {type: sphere, radius: 0.5, material: {type: diffuse, reflectance: 0, "
        "emission: {type: checker, a: 3, b: 1, scale: 0.2}}, transform: [{translate: [0, "
        "1, 0]}]}\n");
    const Light& l = *scene->transport_lights()[0];
    LightSampleContext ctx{{0.2, -1, 0.1}, Normal3()};
    Rng rng(3);
    for (int i = 0; i < 200; ++i) {
        auto s = l.sample_li(ctx, {rng.uniform(), rng.uniform()});
        ASSERT_TRUE(s);
        Ray r(ctx.p, s->wi);
        ShapeHit hit;
        ASSERT_TRUE(scene->intersect(r, 0, kInfinity, &hit));
        IsectPoint isect;
        scene->fill(r, hit, &isect);
        EXPECT_NEAR(hit.t, s->distance, 1e-9 * s->distance);
        EXPECT_EQ(l.L(isect, -s->wi).r, s->L.r);
    }
}

TEST(Lights, BvhSamplerProbabilitiesSumToOneAndMatchItsChoices) {
    // Two hundred lights of every kind: spheres, rectangles, point and spot lights, and
    // an environment.
    std::ostringstream o;
    Rng rng(31);
    auto u = [&] { return rng.uniform() * 2 - 1; };
    for (int i = 0; i < 60; ++i)
        o << "  - {type: sphere, center: [" << 5 * u() << ", " << 5 * u() << ", "
          << 5 * u() << "], radius: " << 0.05 + 0.2 * rng.uniform()
          << ", material: {type: diffuse, emission: " << 0.1 + 5 * rng.uniform()
          << "}}\n";
    for (int i = 0; i < 60; ++i)
        o << "  - {type: rectangle, corner: [" << 5 * u() << ", " << 5 * u() << ", "
          << 5 * u() << "], u: [" << u() << ", " << u() << ", 0], v: [0, " << u() << ", "
          << u() << "], material: {type: diffuse, emission: " << 0.1 + 5 * rng.uniform()
          << "}}\n";
    std::ostringstream lights;
    for (int i = 0; i < 40; ++i)
        lights << "  - {type: point, position: [" << 5 * u() << ", " << 5 * u() << ", "
               << 5 * u() << "], intensity: " << rng.uniform() << "}\n";
    for (int i = 0; i < 40; ++i)
        lights << "  - {type: spot, position: [" << 5 * u() << ", " << 5 * u() << ", "
               << 5 * u() << "], direction: [" << u() << ", -1, " << u()
               << "], angle: " << 10 + 60 * rng.uniform() << "}\n";
    lights << "  - {type: environment, color: 0.1}\n";
    auto scene = test::scene_from(
        "version: 1\ncamera: {position: [0, 0, 9], look_at: [0, "
        "0, 0]}\nrender: {integrator: path}\nlights:\n" +
        lights.str() + "objects:\n" + o.str());
    ASSERT_TRUE(scene->prepare());
    const auto& all = scene->transport_lights();
    ASSERT_EQ(all.size(), 201u);
    for (const char* name : {"bvh", "power", "uniform"}) {
        SCOPED_TRACE(name);
        auto sampler = make_light_sampler(name, all);
        for (int trial = 0; trial < 20; ++trial) {
            LightSampleContext ctx{
                {6 * u(), 6 * u(), 6 * u()},
                trial % 2 ? Normal3(normalize(Vector3{u(), u(), u()})) : Normal3()};
            // The probabilities sum to one, less the chance of choosing no light: the
            // BVH gives up where every light below a node has zero importance (they
            // cannot reach ctx), which the other samplers never do.
            double sum = 0;
            std::vector<double> pmf(all.size());
            for (size_t i = 0; i < all.size(); ++i)
                sum += pmf[i] = sampler->pmf(ctx, all[i]);
            EXPECT_LE(sum, 1 + 1e-9);
            if (std::string(name) != "bvh") {
                EXPECT_NEAR(sum, 1, 1e-9);
            }
            EXPECT_GT(sum, 0.9);
            if (trial % 5) continue;
            const int n = 100000;
            std::vector<double> observed(all.size() + 1, 0), expected(all.size() + 1);
            for (int i = 0; i < n; ++i) {
                auto s = sampler->sample(ctx, rng.uniform());
                if (!s) {
                    observed.back() += 1;
                    continue;
                }
                EXPECT_NEAR(s->pmf, pmf[s->light->index], 1e-12);
                observed[s->light->index] += 1;
            }
            for (size_t i = 0; i < all.size(); ++i) expected[i] = pmf[i] * n;
            expected.back() = std::max(0.0, 1 - sum) * n;
            EXPECT_GT(test::chi_square_p(observed, expected), 1e-3);
        }
    }
}

}  // namespace
}  // namespace snell
