// Distance-estimated fractals against dense sampling of their escape-time inside test.
#include "snell/geometry/fractal.h"

#include <gtest/gtest.h>

#include "snell/geometry/box.h"
#include "snell/geometry/csg.h"
#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

// First t where inside() turns true, sampled every `step`.
double first_inside(const DistanceEstimated& f, const Ray& r, double step, double tmax) {
    for (double t = 0; t < tmax; t += step)
        if (f.inside(r.at(t))) return t;
    return kInfinity;
}

void check(const DistanceEstimated& f, uint64_t seed) {
    Rng rng(seed);
    int hits = 0, facing = 0, agree = 0, rays = 300;
    for (int i = 0; i < rays; ++i) {
        Vector3 a{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
        Point3 o = Point3(normalize(a) * 3);
        Ray r(o,
              normalize(Point3{0.6 * (rng.uniform() - 0.5), 0.6 * (rng.uniform() - 0.5),
                               0.6 * (rng.uniform() - 0.5)} -
                        o));
        ShapeHit h;
        bool hit = f.intersect(r, 0, 0, kInfinity, &h);
        double ref = first_inside(f, r, 1e-3, 6);
        // The estimate is a lower bound: the march never passes the set.
        if (std::isfinite(ref)) {
            EXPECT_TRUE(hit) << i;
        }
        if (!hit) continue;
        ++hits;
        EXPECT_LE(h.t, ref + 5e-3) << i;  // at most a few sampling steps past
        if (std::isfinite(ref) && ref - h.t < 0.02) ++agree;
        IsectPoint isect;
        f.fill(r, h, &isect);
        EXPECT_NEAR(length(isect.normal), 1, 1e-9);
        facing += dot(isect.normal, r.direction) < 0;
    }
    EXPECT_GT(hits, rays / 4);
    // Most hits stop just before the surface the sampling finds; the rest are filaments
    // thinner than the sampling step, which the estimate sees and sampling does not.
    EXPECT_GT(agree, hits * 17 / 20) << agree << " of " << hits;
    EXPECT_GT(facing, hits * 9 / 10);  // gradient normals face the incoming rays
}

TEST(Julia, MarchesToTheSurfaceTheEscapeTestFinds) {
    Real c[4] = {-0.2, 0.6, 0.2, 0};
    check(JuliaSet(Transform(), c, 12, 0, 1e-4), 121);
}

TEST(Mandelbulb, MarchesToTheSurfaceTheEscapeTestFinds) {
    check(Mandelbulb(Transform(), 8, 12, 1e-4), 122);
}

TEST(Mandelbulb, PowerTwoSliceContainsTheOrigin) {
    Mandelbulb m(Transform(), 8, 12, 1e-4);
    EXPECT_TRUE(m.inside(Point3(0, 0, 0)));
    EXPECT_FALSE(m.inside(Point3(1.3, 0, 0)));
    EXPECT_EQ(m.distance(Point3(0, 0, 0)), 0);
    EXPECT_GT(m.distance(Point3(2, 0, 0)), 0.1);
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

TEST(Mandelbulb, IsAClosedSolidForCsg) {
    // The bulb minus a box over z > 0: along a ray in z = -0.2 nothing is removed; along
    // one in z = 0.2 everything is.
    std::vector<std::unique_ptr<Shape>> kids;
    kids.push_back(std::make_unique<Mandelbulb>(Transform(), 8, 8, 1e-4));
    kids.push_back(
        std::make_unique<Box>(Transform(), Point3(-2, -2, 0), Point3(2, 2, 2)));
    Csg half(CsgOp::kDifference, std::move(kids));
    Mandelbulb whole(Transform(), 8, 8, 1e-4);
    Ray kept(Point3(-3, 0.1, -0.2), Vector3(1, 0, 0));
    std::vector<Crossing> xs;
    bool start;
    half.crossings(kept, &xs, &start);
    ASSERT_GE(xs.size(), 2u);
    ShapeHit h;
    ASSERT_TRUE(whole.intersect(kept, 0, 0, kInfinity, &h));
    EXPECT_NEAR(xs[0].t, h.t, 1e-9);
    Ray cut(Point3(-3, 0.1, 0.2), Vector3(1, 0, 0));
    half.crossings(cut, &xs, &start);
    EXPECT_TRUE(xs.empty());
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// With the only light at the eye, every visible point is lit: a black pixel on the set
// is a surface point whose shadow ray found the set again (the defect of rays leaving a
// distance-estimated surface inside the marching tolerance).
void no_self_shadowing(const std::string& object) {
    auto scene = test::scene_from(
        "version: 1\nimage: {width: 120, height: 120}\n"
        "camera: {position: [0, 0.3, 3.2], look_at: [0, 0, 0], "
        "fov: 40}\n"
        "lights: [{type: point, position: [0, 0.3, 3.2]}]\n"
        "objects:\n  - " +
        object + "\n");
    Image im = test::render_scene(*scene);
    int on_set = 0, black = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            Ray r = scene->camera().generate(x + 0.5, y + 0.5);
            ShapeHit h;
            if (!scene->intersect(r, 0, kInfinity, &h)) continue;
            ++on_set;
            black += im.at(x, y).max_component() == 0;
        }
    EXPECT_GT(on_set, 1000);
    EXPECT_LT(black, on_set / 200) << black << " of " << on_set << " pixels are black";
}

TEST(Fractal, SurfacesDoNotShadowThemselves) {
    no_self_shadowing(
        "{type: julia, c: [-0.2, 0.6, 0.2, 0], accuracy: 1e-4, material: {color: 1, "
        "ambient: 0}}");
    no_self_shadowing(
        "{type: mandelbulb, power: 8, iterations: 10, accuracy: 1e-4, transform: "
        "[{scale: "
        "1.3}], material: {color: 1, ambient: 0}}");
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// A fractal inside a group, and instanced twice, renders as the same fractal alone
// (a fractal under a group's transform once crashed the renderer).
TEST(Fractal, InGroupsAndInstancesAsAlone) {
    const std::string head =
        "version: 1\nimage: {width: 48, height: 48}\n"
        "camera: {position: [0, 0, 4], look_at: [0, 0, 0], fov: 40}\n"
        "lights: [{type: point, position: [2, 3, 4]}]\n";
    const std::string julia = "{type: julia, c: [-0.2, 0.6, 0.2, 0], accuracy: 1e-3}";
    Image alone = test::render_text(head + "objects: [" + julia + "]\n");
    Image grouped = test::render_text(
        head +
        "objects: [{type: group, transform: [{translate: [0, 0, 0]}], children: [" +
        julia + "]}]\n");
    Image instanced = test::render_text(
        head + "definitions: {j: {type: group, children: [" + julia +
        "]}}\nobjects: [{type: instance, of: j}, {type: instance, of: j, transform: "
        "[{translate: [0, 0, -40]}]}]\n");
    EXPECT_LT(test::max_difference(alone, grouped), 1e-9);
    EXPECT_LT(test::fraction_differing(alone, instanced, 1e-3), 0.002);
    int lit = 0;
    for (const Color& c : alone.pixels) lit += c.max_component() > 0.2;
    EXPECT_GT(lit, 200);
}

}  // namespace
}  // namespace snell
