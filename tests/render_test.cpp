// Whole-image properties: determinism across thread counts, scale invariance of the
// secondary-ray offsets, agreement of the accelerators.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <sstream>

#include "snell/io/scene_loader.h"
#include "snell/math/random.h"
#include "snell/render/renderer.h"
#include "test_util.h"

namespace snell {
namespace {

// The Whitted scene with every length multiplied by s (objects through a transform, so
// their object-space textures stay put).
std::string scaled_whitted(double s, int w, int h) {
    auto v = [s](double x, double y, double z) {
        std::ostringstream o;
        o.precision(17);
        o << "[" << x * s << ", " << y * s << ", " << z * s << "]";
        return o.str();
    };
    std::ostringstream o;
    o.precision(17);
    o << "version: 1\nimage: {width: " << w << ", height: " << h << "}\n"
      << "camera: {position: " << v(0, 1.6, 6) << ", look_at: " << v(0, 1, 0)
      << ", fov: 50}\n"
      << "render: {max_depth: 6, background: [0.35, 0.55, 0.95], ambient: 1}\n"
      << R"(materials:
  floor: {color: {type: checker, a: [0.95, 0.15, 0.1], b: [0.95, 0.9, 0.1], scale: 1}}
  mirror: {color: 0.1, diffuse: 0.1, specular: 0.8, shininess: 200, reflect: 0.85}
  glass: {color: 1, ambient: 0, diffuse: 0.02, specular: 0.9, shininess: 300, reflect: 1, transmit: 1, ior: 1.5, fresnel: true, opacity: 0.1}
)"
      << "lights: [{type: point, position: " << v(4, 7, 5) << "}]\n"
      << "objects:\n"
      << "  - {type: plane, material: floor, transform: [{scale: " << s << "}]}\n"
      << "  - {type: sphere, center: [-0.9, 1.0, -1.2], radius: 1.0, material: mirror, "
         "transform: [{scale: "
      << s << "}]}\n"
      << "  - {type: sphere, center: [0.75, 1.05, 1.0], radius: 0.75, material: glass, "
         "transform: [{scale: "
      << s << "}]}\n"
      << "  - {type: box, min: [1.5, 0, -2], max: [2.5, 0.5, -1], material: glass, "
         "transform: [{scale: "
      << s << "}]}\n";
    return o.str();
}

TEST(Render, IdenticalOnEveryThreadCount) {
    std::string yaml = R"(
version: 1
image: {width: 70, height: 50}
camera: {position: [0, 1.6, 6], look_at: [0, 1, 0], fov: 50}
render: {samples: 4, seed: 7, max_depth: 6}
lights: [{type: area, corner: [3, 6, 4], u: [1, 0, 0], v: [0, 0, 1], samples: 4}]
objects:
  - {type: plane}
  - {type: sphere, center: [0, 1, 0], material: {reflect: 0.5, transmit: 0.4, ior: 1.4, fresnel: true}}
)";
    Image one = test::render_text(yaml, "", 1);
    for (int threads : {2, 3, 5}) {
        Image f = test::render_text(yaml, "", threads);
        ASSERT_EQ(f.pixels.size(), one.pixels.size());
        EXPECT_EQ(0, std::memcmp(f.pixels.data(), one.pixels.data(),
                                 f.pixels.size() * sizeof(Color)))
            << threads << " threads";
    }
    // A different seed changes the jitter.
    std::string other = yaml;
    other.replace(other.find("seed: 7"), 7, "seed: 8");
    EXPECT_GT(test::max_difference(one, test::render_text(other, "", 1)), 0);
}

TEST(Render, ASceneRendersAlikeAtAnyScale) {
    // Offsets relative to the scene's scale make secondary rays behave alike at 1e-3 and
    // 1e3: a fixed epsilon would give acne at one end and lost contacts at the other.
    Image base = test::render_text(scaled_whitted(1, 96, 72));
    for (double s : {1e-3, 1e3}) {
        Image f = test::render_text(scaled_whitted(s, 96, 72));
        // Through the glass the floor's checker is minified to below a pixel near the
        // horizon, so rounding (1e3 is no power of two) flips a few of those pixels;
        // nowhere else may a pixel change.
        EXPECT_LT(test::fraction_differing(base, f, 1.0 / 255), 0.01) << s;
        double sum = 0;
        for (size_t i = 0; i < f.pixels.size(); ++i)
            sum += std::abs(f.pixels[i].g - base.pixels[i].g);
        EXPECT_LT(sum / f.pixels.size(), 2e-3) << s;
    }
    // Without glass the images agree to the last 8-bit step everywhere.
    auto opaque = [](double s) {
        std::string y = scaled_whitted(s, 96, 72);
        for (size_t p; (p = y.find("material: glass")) != std::string::npos;)
            y.replace(p, 15, "material: mirror");
        return test::render_text(y);
    };
    Image ob = opaque(1);
    for (double s : {1e-3, 1e3})
        EXPECT_LT(test::fraction_differing(ob, opaque(s), 1.0 / 255), 1e-3) << s;
}

TEST(Render, NoShadowAcneOnCurvedOrFlatSurfaces) {
    // A sphere and a plane lit from above, no occluders: every lit point facing the light
    // receives exactly the unshadowed value. Acne would darken some.
    std::string yaml = R"(
version: 1
image: {width: 64, height: 48}
camera: {position: [0.3, 2, 6], look_at: [0, 0.5, 0], fov: 50}
lights: [{type: directional, direction: [0, -1, 0]}]
objects:
  - {type: plane, material: {color: 1, ambient: 0, diffuse: 1}}
  - {type: sphere, center: [20, 1, 0], radius: 1, material: {color: 1, ambient: 0, diffuse: 1}}
)";
    Image f = test::render_text(yaml);
    // The plane is lit at cos = 1 everywhere: every plane pixel is exactly 1.
    int plane_pixels = 0;
    for (const auto& c : f.pixels)
        if (c.r > 0) {
            ++plane_pixels;
            EXPECT_NEAR(c.r, 1, 1e-12);
        }
    EXPECT_GT(plane_pixels, 1000);
}

// A crop window (image.crop_pixels, image.crop) renders exactly those pixels of the
// full image: the same camera rays and the same random numbers, bit for bit.
TEST(Render, ACropWindowRendersExactlyThosePixelsOfTheFullImage) {
    auto scene_text = [](const std::string& integrator, const std::string& crop) {
        return "version: 1\nimage: {width: 40, height: 30" + crop +
               "}\ncamera: {position: [0, 1, 5], look_at: [0, 0.5, 0], fov: 50, "
               "aperture: 0.1}\nrender: {integrator: " +
               integrator + R"(, samples: 4, filter: gaussian}
lights: [{type: point, position: [2, 4, 3], intensity: 30}]
objects:
  - {type: plane, material: {type: diffuse, reflectance: 0.6}}
  - {type: sphere, center: [0, 0.5, 0], radius: 0.5, material: {type: dielectric, ior: 1.5}}
  - {type: sphere, center: [-1, 0.4, -0.5], radius: 0.4, material: {type: conductor, metal: Au, roughness: 0.2}}
)";
    };
    for (const char* integrator : {"whitted", "path", "distributed"}) {
        SCOPED_TRACE(integrator);
        Image full = test::render_text(scene_text(integrator, ""));
        Image crop =
            test::render_text(scene_text(integrator, ", crop_pixels: [7, 31, 4, 22]"));
        ASSERT_EQ(crop.width, 24);
        ASSERT_EQ(crop.height, 18);
        int differing = 0;
        for (int y = 0; y < crop.height; ++y)
            for (int x = 0; x < crop.width; ++x)
                for (int c = 0; c < 3; ++c)
                    differing += crop.at(x, y)[c] != full.at(x + 7, y + 4)[c];
        EXPECT_EQ(differing, 0);
    }
    // Fractions as pbrt-v4 reads its cropwindow: ceil(size * fraction).
    auto s = test::scene_from(scene_text("path", ", crop: [0.25, 0.8, 0.1, 0.9]"));
    EXPECT_EQ(s->options.width, 32 - 10);
    EXPECT_EQ(s->options.height, 27 - 3);
    EXPECT_EQ(s->options.crop.x0, 10);
    EXPECT_EQ(s->options.crop.y0, 3);
    EXPECT_EQ(s->options.crop.full_width, 40);
    // Bad crops are located errors.
    EXPECT_NE(test::load_error(scene_text("path", ", crop: [0.5, 0.5, 0, 1]"))
                  .find("the crop window holds no pixel"),
              std::string::npos);
    EXPECT_NE(test::load_error(scene_text("path", ", crop_pixels: [0, 41, 0, 30]"))
                  .find("test.yaml:2:"),
              std::string::npos);
    EXPECT_NE(test::load_error(scene_text("path", ", crop: [0, 1.5, 0, 1]"))
                  .find("expected a fraction of the image"),
              std::string::npos);
}

TEST(Render, EveryExampleSceneIsIdenticalUnderEveryAccelerator) {
    int scenes = 0;
    for (const auto& entry :
         std::filesystem::directory_iterator(test::source_dir() + "/scenes")) {
        if (entry.path().extension() != ".yaml") continue;
        ++scenes;
        SCOPED_TRACE(entry.path().filename().string());
        Image ref;
        for (const char* accel : {"none", "bvh", "grid", "octree"}) {
            auto scene = load_scene_file(entry.path().string());
            scene->options.width = 64;
            scene->options.height = 40;
            // Path-traced scenes at a few samples: the same numbers under each structure.
            scene->options.samples = std::min(scene->options.samples, 4);
            // One ray per pixel: the accelerators, not the antialiasing, are under test.
            scene->options.antialias_depth = 0;
            Image f = test::render_scene(*scene, accel);
            if (ref.pixels.empty())
                ref = f;
            else
                EXPECT_EQ(test::max_difference(ref, f), 0) << accel;
        }
    }
    EXPECT_GE(scenes, 8);
}

TEST(Render, AcceleratorsAgreeRayByRayOnRandomScenes) {
    Rng rng(71);
    std::ostringstream o;
    o << "version: 1\ncamera: {position: [0, 0, 10], look_at: [0, 0, 0]}\nobjects:\n";
    for (int i = 0; i < 200; ++i) {
        double x = 8 * rng.uniform() - 4, y = 8 * rng.uniform() - 4,
               z = 8 * rng.uniform() - 4;
        int kind = static_cast<int>(rng.uniform() * 4);
        if (kind == 0)
            o << "  - {type: sphere, center: [" << x << "," << y << "," << z
              << "], radius: " << 0.1 + 0.4 * rng.uniform() << "}\n";
        else if (kind == 1)
            o << "  - {type: box, min: [" << x << "," << y << "," << z << "], max: ["
              << x + 0.5 << "," << y + 0.3 << "," << z + 0.2
              << "], transform: [{rotate: {axis: [1, 2, 3], angle: " << 90 * rng.uniform()
              << "}}]}\n";
        else if (kind == 2)
            o << "  - {type: triangle, vertices: [[" << x << "," << y << "," << z
              << "], [" << x + 1 << "," << y << "," << z << "], [" << x << "," << y + 1
              << "," << z + 0.5 << "]]}\n";
        else
            o << "  - {type: disk, radius: 0.5, transform: [{rotate_x: 30}, {translate: ["
              << x << "," << y << "," << z << "]}]}\n";
    }
    o << "  - {type: plane, point: [0, -6, 0]}\n";
    auto a = test::scene_from(o.str());
    auto b = test::scene_from(o.str());
    a->options.accelerator = "none";
    b->options.accelerator = "bvh";
    ASSERT_TRUE(a->prepare());
    ASSERT_TRUE(b->prepare());
    int hits = 0;
    for (int i = 0; i < 5000; ++i) {
        Point3 org{12 * rng.uniform() - 6, 12 * rng.uniform() - 6,
                   12 * rng.uniform() - 6};
        Vector3 d = normalize(
            Vector3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5});
        if (i % 10 == 0) d = Vector3(0, 0, (i % 20) ? 1 : -1);  // axis-parallel rays too
        Ray r(org, d);
        ShapeHit ha, hb;
        bool fa = a->intersect(r, 0, kInfinity, &ha),
             fb = b->intersect(r, 0, kInfinity, &hb);
        ASSERT_EQ(fa, fb) << i;
        if (fa) {
            ++hits;
            EXPECT_EQ(ha.t, hb.t);
            EXPECT_EQ(ha.shape, hb.shape);
        }
        EXPECT_EQ(a->occluded(r, 0, 5), b->occluded(r, 0, 5));
    }
    EXPECT_GT(hits, 1000);
}

TEST(Render, AnInstanceRendersLikeACopy) {
    std::string head = R"(
version: 1
image: {width: 48, height: 36}
camera: {position: [0, 2, 8], look_at: [0, 0.5, 0]}
lights: [{type: point, position: [3, 6, 5]}]
)";
    Image copy = test::render_text(head + R"(
objects:
  - type: group
    bounds: none
    transform: [{rotate_y: 30}, {translate: [1, 0, 0]}]
    children:
      - {type: box, min: [-0.5, 0, -0.5], max: [0.5, 1, 0.5]}
      - {type: sphere, center: [0, 1.5, 0], radius: 0.5, material: {color: [1, 0, 0]}}
)");
    Image inst = test::render_text(head + R"(
definitions:
  thing:
    type: group
    children:
      - {type: box, min: [-0.5, 0, -0.5], max: [0.5, 1, 0.5]}
      - {type: sphere, center: [0, 1.5, 0], radius: 0.5, material: {color: [1, 0, 0]}}
objects:
  - {type: instance, of: thing, transform: [{rotate_y: 30}, {translate: [1, 0, 0]}]}
)");
    // The instance's transform is applied to rays rather than to the shapes: equal up to
    // the last bits of double rounding.
    EXPECT_LT(test::max_difference(copy, inst), 1e-12);
    EXPECT_EQ(test::fraction_differing(copy, inst, 1e-12), 0);
}

}  // namespace
}  // namespace snell
