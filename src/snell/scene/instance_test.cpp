// Hierarchies and instances: bounding volumes of every kind reject without changing the
// image, prototypes are shared, instances nest, media stay apart across instances.
#include "snell/scene/instance.h"

#include <gtest/gtest.h>

#include <sstream>

#include "snell/io/scene_loader.h"
#include "snell/render/renderer.h"
#include "test_util.h"

namespace snell {
namespace {

// A row of groups, each a few shapes, rotated so that OBBs differ from AABBs.
std::string groups(const std::string& bounds) {
    std::ostringstream o;
    o << R"(version: 1
image: {width: 64, height: 40}
camera: {position: [0, 3, 9], look_at: [0, 0.5, 0], fov: 50}
lights: [{type: point, position: [3, 6, 5]}]
objects:
  - {type: plane, material: {color: 0.5}}
)";
    for (int i = 0; i < 5; ++i)
        o << "  - {type: group, bounds: " << bounds
          << ", transform: [{rotate: {axis: [1, 1, 0], angle: " << 20 * i
          << "}}, {translate: [" << (i - 2) * 1.6 << ", 0.8, 0]}], children: ["
          << "{type: box, min: [-0.6, -0.1, -0.1], max: [0.6, 0.1, 0.1]}, "
          << "{type: sphere, center: [0.5, 0.2, 0], radius: 0.2, material: {color: [1, "
             "0, 0]}}, "
          << "{type: cylinder, radius: 0.1, height: 0.5}]}\n";
    return o.str();
}

TEST(Instance, EveryBoundingVolumeGivesTheSameImageAndRejectsRays) {
    Image ref = test::render_text(groups("none"), "none");
    for (const char* kind : {"sphere", "aabb", "obb", "slabs"}) {
        SCOPED_TRACE(kind);
        bounds_stats_reset();
        // Exhaustive search at the top, so that the volumes alone cull (slide 46); under
        // a BVH an AABB never rejects what the BVH's own box let through.
        Image f = test::render_text(groups(kind), "none");
        EXPECT_LT(test::max_difference(ref, f), 1e-12);
        BoundsStats s = bounds_stats_total();
        int k = static_cast<int>(std::string(kind) == "sphere" ? BoundsKind::kSphere
                                 : std::string(kind) == "aabb" ? BoundsKind::kAabb
                                 : std::string(kind) == "obb"  ? BoundsKind::kObb
                                                               : BoundsKind::kSlabs);
        EXPECT_GT(s.tests[k], 100u);
        EXPECT_GT(s.rejections[k], 0u);
        EXPECT_LT(s.rejections[k], s.tests[k]);
    }
}

TEST(Instance, TighterVolumesRejectMore) {
    // A long thin rotated box: its OBB is tight, its sphere loose.
    auto rejections = [](const char* kind) {
        bounds_stats_reset();
        test::render_text(groups(kind), "none");
        BoundsStats s = bounds_stats_total();
        uint64_t tests = 0, rej = 0;
        for (int k = 1; k < kBoundsKinds; ++k)
            tests += s.tests[k], rej += s.rejections[k];
        return double(rej) / tests;
    };
    double obb = rejections("obb"), aabb = rejections("aabb"),
           sphere = rejections("sphere");
    EXPECT_GE(obb, aabb);
    EXPECT_GT(aabb, sphere);
}

TEST(Instance, APrototypeIsBuiltOnceForEveryInstance) {
    auto scene = test::scene_from(R"(
version: 1
camera: {position: [0, 0, 9], look_at: [0, 0, 0]}
definitions:
  ball: {type: sphere, radius: 0.5}
objects:
  - {type: instance, of: ball, transform: [{translate: [-1, 0, 0]}]}
  - {type: instance, of: ball, transform: [{translate: [1, 0, 0]}]}
  - {type: instance, of: ball, transform: [{translate: [0, 1, 0]}]}
)");
    ASSERT_EQ(scene->shapes().size(), 3u);
    ASSERT_EQ(scene->prototypes.size(), 1u);
    for (const Shape* s : scene->shapes()) {
        auto* inst = dynamic_cast<const Instance*>(s);
        ASSERT_NE(inst, nullptr);
        EXPECT_EQ(&inst->prototype(), scene->prototypes[0].get());
    }
}

TEST(Instance, NestedInstancesRenderLikeFlatCopies) {
    std::string head = R"(
version: 1
image: {width: 48, height: 36}
camera: {position: [0, 3, 8], look_at: [0, 0.5, 0]}
lights: [{type: point, position: [3, 6, 5]}]
)";
    Image flat = test::render_text(head + R"(
objects:
  - {type: sphere, radius: 0.4, transform: [{translate: [0.5, 0, 0]}, {rotate_y: 45}, {translate: [-1, 0, 0]}]}
  - {type: sphere, radius: 0.4, transform: [{translate: [-0.5, 0, 0]}, {rotate_y: 45}, {translate: [-1, 0, 0]}]}
  - {type: sphere, radius: 0.4, transform: [{translate: [0.5, 0, 0]}, {rotate_y: 45}, {translate: [1, 0, 0]}]}
  - {type: sphere, radius: 0.4, transform: [{translate: [-0.5, 0, 0]}, {rotate_y: 45}, {translate: [1, 0, 0]}]}
)");
    Image nested = test::render_text(head + R"(
definitions:
  ball: {type: sphere, radius: 0.4}
  pair:
    type: group
    children:
      - {type: instance, of: ball, transform: [{translate: [0.5, 0, 0]}]}
      - {type: instance, of: ball, transform: [{translate: [-0.5, 0, 0]}]}
objects:
  - {type: instance, of: pair, bounds: slabs, transform: [{rotate_y: 45}, {translate: [-1, 0, 0]}]}
  - {type: instance, of: pair, bounds: sphere, transform: [{rotate_y: 45}, {translate: [1, 0, 0]}]}
)");
    EXPECT_LT(test::max_difference(flat, nested), 1e-9);
}

TEST(Instance, EachInstanceOfAGlassObjectIsItsOwnMedium) {
    std::string head = R"(
version: 1
image: {width: 40, height: 30}
camera: {position: [0, 0.5, 6], look_at: [0, 0, 0]}
render: {background: [0.3, 0.5, 0.9], max_depth: 8}
materials: {glass: {color: 1, ambient: 0, diffuse: 0, transmit: 1, reflect: 1, ior: 1.5, fresnel: true}}
)";
    Image plain = test::render_text(head + R"(
objects:
  - {type: plane, point: [0, -1, 0], material: {color: {type: checker, a: 1, b: 0.2, scale: 0.5}}}
  - {type: sphere, radius: 0.8, material: glass, transform: [{translate: [-0.5, 0, 0]}]}
  - {type: sphere, radius: 0.8, material: glass, transform: [{translate: [0.5, 0, -0.3]}]}
)");
    Image inst = test::render_text(head + R"(
definitions: {ball: {type: sphere, radius: 0.8, material: glass}}
objects:
  - {type: plane, point: [0, -1, 0], material: {color: {type: checker, a: 1, b: 0.2, scale: 0.5}}}
  - {type: instance, of: ball, transform: [{translate: [-0.5, 0, 0]}]}
  - {type: instance, of: ball, transform: [{translate: [0.5, 0, -0.3]}]}
)");
    EXPECT_LT(test::fraction_differing(plain, inst, 1e-6), 0.01);
}

}  // namespace
}  // namespace snell
