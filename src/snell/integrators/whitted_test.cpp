// End-to-end renders compared with images computed analytically.
#include "snell/integrators/whitted.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "snell/render/renderer.h"
#include "snell/scene/input_error.h"
#include "snell/shading/fresnel.h"
#include "test_util.h"

namespace snell {
namespace {

using test::render_text;
using test::scene_from;

// A camera looking straight down at the plane y = 0 from height 4.
const char* kTopCamera = R"(
version: 1
image: {width: 24, height: 16}
camera: {position: [0, 4, 0], look_at: [0, 0, 0], up: [0, 0, -1], fov: 60}
)";

// Where the camera's ray through pixel (x, y) meets y = 0.
Point3 ground_point(const Scene& s, int x, int y) {
    Ray r = s.camera().generate(x + 0.5, y + 0.5);
    return r.at(-r.origin.y / r.direction.y);
}

TEST(Whitted, LambertPlaneUnderAPointLightMatchesTheLocalModel) {
    std::string yaml = std::string(kTopCamera) + R"(
render: {ambient: [0.5, 0.5, 0.5]}
lights: [{type: point, position: [1, 3, 0.5], color: [1, 0.8, 0.6], intensity: 7, attenuation: [0, 0, 1]}]
objects:
  - {type: plane, material: {color: [0.6, 0.7, 0.8], ambient: 0.2, diffuse: 0.7}}
)";
    auto scene = scene_from(yaml);
    Image f = test::render_scene(*scene);
    Point3 light(1, 3, 0.5);
    Color c(0.6, 0.7, 0.8), e(7, 5.6, 4.2);
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            Point3 p = ground_point(*scene, x, y);
            Vector3 l = light - p;
            double d2 = dot(l, l), cos = l.y / std::sqrt(d2);
            Color expect = c * Color(0.5) * 0.2 + e * c * (0.7 * cos / d2);
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.at(x, y)[k], expect[k], 1e-9);
        }
}

TEST(Whitted, PhongHighlightFollowsTheMirrorDirection) {
    std::string yaml = std::string(kTopCamera) + R"(
lights: [{type: directional, direction: [0, -1, 0], intensity: 1}]
objects:
  - {type: plane, material: {color: 0, ambient: 0, diffuse: 0, specular: 0.5, shininess: 20}}
)";
    auto scene = scene_from(yaml);
    Image f = test::render_scene(*scene);
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            Ray r = scene->camera().generate(x + 0.5, y + 0.5);
            // L = +y, R = L mirrored about N = +y is +y; V = -d.
            double expect = 0.5 * std::pow(std::max(0.0, -r.direction.y), 20);
            EXPECT_NEAR(f.at(x, y).r, expect, 1e-9);
        }
}

// Penetration of a shadow ray through occluders, measured directly.
Color shadow_penetration(const std::string& occluders) {
    std::string yaml = std::string(kTopCamera) + "objects:\n" + occluders;
    auto scene = scene_from(yaml);
    scene->prepare();
    WhittedIntegrator w(*scene, make_scene_sampler(*scene), make_scene_filter(*scene));
    RayCounts counts;
    Ray r(Point3(0, 0, 0), Vector3(0, 1, 0));
    return w.penetration(r, kInfinity, counts);
}

TEST(Whitted, ShadowRaysAreFilteredByTransparentOccluders) {
    // One crossing of a disk: (1 - opacity) * colour.
    Color p = shadow_penetration(
        "  - {type: disk, radius: 1, transform: [{translate: [0, 1, 0]}], material: "
        "{color: [1, 0.5, 0.8], opacity: 0.5}}\n");
    EXPECT_NEAR(p.r, 0.5, 1e-15);
    EXPECT_NEAR(p.g, 0.25, 1e-15);
    EXPECT_NEAR(p.b, 0.4, 1e-15);
    // A closed box is crossed twice.
    p = shadow_penetration(
        "  - {type: box, min: [-1, 1, -1], max: [1, 2, 1], material: {color: 1, opacity: "
        "0.5}}\n");
    EXPECT_NEAR(p.r, 0.25, 1e-15);
    // Opacity 1 blocks.
    p = shadow_penetration(
        "  - {type: disk, radius: 1, transform: [{translate: [0, 1, 0]}], material: "
        "{color: 1, opacity: 1}}\n");
    EXPECT_EQ(p, Color(0));
    // Opacity 0.99 leaves 0.01, below the cutoff 0.02: blocked.
    p = shadow_penetration(
        "  - {type: disk, radius: 1, transform: [{translate: [0, 1, 0]}], material: "
        "{color: 1, opacity: 0.99}}\n");
    EXPECT_EQ(p, Color(0));
    // Two disks of opacity 0.8: 0.04, then 0.2 * 0.2 = 0.04 > 0.02 passes.
    p = shadow_penetration(
        "  - {type: disk, radius: 1, transform: [{translate: [0, 1, 0]}], material: "
        "{color: 1, opacity: 0.8}}\n"
        "  - {type: disk, radius: 1, transform: [{translate: [0, 2, 0]}], material: "
        "{color: 1, opacity: 0.8}}\n");
    EXPECT_NEAR(p.r, 0.04, 1e-15);
}

TEST(Whitted, ShadowedPlaneImageMatchesThePenetration) {
    for (double opacity : {1.0, 0.5, 0.99}) {
        std::string yaml = std::string(kTopCamera) + R"(
render: {ambient: [1, 1, 1]}
lights: [{type: directional, direction: [0, -1, 0], intensity: 1}]
objects:
  - {type: plane, material: {color: 1, ambient: 0.1, diffuse: 0.8}}
  - type: disk
    radius: 0.5
    transform: [{translate: [0, 1, 0]}]
    material: {color: 1, ambient: 0, diffuse: 0, transmit: 1, opacity: )" +
                           std::to_string(opacity) + "}\n";
        auto scene = scene_from(yaml);
        Image f = test::render_scene(*scene);
        double p = opacity == 0.99 ? 0 : 1 - opacity;  // 0.01 is below the cutoff
        int under = 0;
        for (int y = 0; y < f.height; ++y)
            for (int x = 0; x < f.width; ++x) {
                Point3 g = ground_point(*scene, x, y);
                double r = std::hypot(g.x, g.z);
                // The camera looks through the disk (transmit 1, ior 1, no bending).
                if (r < 0.45 && std::hypot(g.x, g.z) * 0.75 < 0.45) {
                    ++under;
                    EXPECT_NEAR(f.at(x, y).r, 0.1 + 0.8 * p, 1e-9) << opacity;
                } else if (r > 0.8) {
                    EXPECT_NEAR(f.at(x, y).r, 0.9, 1e-9);
                }
            }
        EXPECT_GT(under, 4);
    }
}

TEST(Whitted, GlassHalfSpaceReflectsTheFresnelReflectance) {
    // A reflect-only dielectric plane under a white sky: every pixel is R(theta).
    std::string yaml = R"(
version: 1
image: {width: 32, height: 24}
camera: {position: [0, 1, 0], look_at: [0, 0, -3], fov: 80}
render: {background: [1, 1, 1]}
objects:
  - {type: plane, material: {color: 0, ambient: 0, diffuse: 0, reflect: 1, ior: 1.5, fresnel: true}}
)";
    auto scene = scene_from(yaml);
    Image f = test::render_scene(*scene);
    int below = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            Ray r = scene->camera().generate(x + 0.5, y + 0.5);
            if (r.direction.y >= 0) {
                EXPECT_DOUBLE_EQ(f.at(x, y).r, 1);
                continue;
            }
            ++below;
            double expect = fresnel_dielectric(-r.direction.y, 1, 1.5);
            EXPECT_NEAR(f.at(x, y).r, expect, 1e-9);
        }
    EXPECT_GT(below, 100);
}

TEST(Whitted, BeerLambertAbsorptionThroughASlab) {
    std::string yaml = R"(
version: 1
image: {width: 8, height: 8}
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 5}
render: {background: [1, 1, 1]}
objects:
  - type: box
    min: [-10, -10, -0.75]
    max: [10, 10, 0.75]
    material: {color: 0, ambient: 0, diffuse: 0, transmit: 1, ior: 1, absorption: [0.2, 1, 3]}
)";
    auto scene = scene_from(yaml);
    Image f = test::render_scene(*scene);
    Ray r = scene->camera().generate(0.5, 0.5);
    double d = 1.5 / -r.direction.z;  // path length inside the slab
    // Tolerance: secondary rays start 1e-9 (relative) off the surface.
    EXPECT_NEAR(f.at(0, 0).r, std::exp(-0.2 * d), 1e-7);
    EXPECT_NEAR(f.at(0, 0).g, std::exp(-1 * d), 1e-7);
    EXPECT_NEAR(f.at(0, 0).b, std::exp(-3 * d), 1e-7);
}

TEST(Whitted, RecursionStopsAtMaxDepthAndMinStrength) {
    // Inside a closed box of emissive half-mirrors: e (1 + 1/2 + ... + 1/2^D), the ray
    // past max_depth returning the (black) background.
    auto render_value = [](int max_depth, double min_strength) {
        std::string yaml = R"(
version: 1
image: {width: 1, height: 1}
camera: {position: [0, 0, 0], look_at: [0, 0, -1], fov: 10}
render: {max_depth: )" + std::to_string(max_depth) +
                           ", min_strength: " + std::to_string(min_strength) + R"(}
objects:
  - {type: box, min: [-1, -1, -1], max: [1, 1, 1], material: {color: 0, ambient: 0, diffuse: 0, emission: 1, reflect: 0.5}}
)";
        return render_text(yaml).at(0, 0).r;
    };
    for (int depth : {0, 1, 2, 5}) {
        double expect = 2 * (1 - std::pow(0.5, depth + 1));
        EXPECT_NEAR(render_value(depth, 0), expect, 1e-12) << depth;
    }
    // Strengths 0.5, 0.25, 0.125: below 0.2 the third bounce is not traced.
    EXPECT_NEAR(render_value(10, 0.2), 1 + 0.5 + 0.25, 1e-12);
}

// A horizontal pane of glass seen through by a camera from above.
std::string nested(const std::string& objects) {
    return R"(
version: 1
image: {width: 24, height: 24}
camera: {position: [0.3, 0.2, 6], look_at: [0, 0, 0], fov: 40}
render: {background: [0.2, 0.4, 0.9], max_depth: 8}
lights: [{type: point, position: [2, 5, 4]}]
materials:
  glass: {color: 1, ambient: 0, diffuse: 0, transmit: 1, ior: 1.5}
objects:
  - {type: plane, point: [0, -2, 0], material: {color: {type: checker, a: 1, b: 0.1, scale: 0.5}}}
)" + objects;
}

TEST(Whitted, AnInnerSurfaceOfTheSameIndexDoesNotRefract) {
    Image one = render_text(nested("  - {type: sphere, radius: 1.5, material: glass}\n"));
    Image two =
        render_text(nested("  - {type: sphere, radius: 1.5, material: glass}\n"
                           "  - {type: sphere, radius: 0.7, material: glass}\n"));
    EXPECT_LT(test::max_difference(one, two), 1e-9);
    // ... while an inner sphere of another index does.
    Image other = render_text(nested(
        "  - {type: sphere, radius: 1.5, material: glass}\n"
        "  - {type: sphere, radius: 0.7, material: {color: 1, ambient: 0, diffuse: 0, "
        "transmit: 1, ior: 2.4}}\n"));
    EXPECT_GT(test::max_difference(one, other), 0.05);
}

TEST(Whitted, TouchingDielectricsOfOneIndexActAsOneBlock) {
    Image one = render_text(
        nested("  - {type: box, min: [-1, -1, -1], max: [1, 1, 1], material: glass}\n"));
    Image two = render_text(
        nested("  - {type: box, min: [-1, -1, -1], max: [0, 1, 1], material: glass}\n"
               "  - {type: box, min: [0, -1, -1], max: [1, 1, 1], material: glass}\n"));
    EXPECT_LT(test::fraction_differing(one, two, 1e-6), 0.01);
}

TEST(Whitted, TotalInternalReflectionKeepsTheTransmittedWeight) {
    // A ray inside glass meets the surface past the critical angle: without Fresnel the
    // refracted ray turns into a mirror ray weighted by `transmit`; with Fresnel R = 1.
    for (bool fresnel : {false, true}) {
        std::string yaml = std::string(R"(
version: 1
image: {width: 1, height: 1}
camera: {position: [0, -1, 0], look_at: [3, 0, 0], fov: 1}
render: {background: [1, 1, 1], max_depth: 3}
objects:
  - type: plane
    material: {color: 0, ambient: 0, diffuse: 0, ior: 1.5, transmit: 0.5, reflect: )") +
                           (fresnel ? "1, fresnel: true" : "0") + "}\n" + R"(
  - {type: plane, point: [0, -60, 0], material: {color: 0, ambient: 0, diffuse: 0, emission: 0.25}}
)";
        // The camera starts inside the glass half-space below the plane (a medium it does
        // not know it is in: the leaving side takes the object's own index), looking up
        // at 18.4 degrees above the horizon: 71.6 degrees of incidence, past the critical
        // 41.8. The mirror ray then goes down to the emissive plane.
        double v = render_text(yaml).at(0, 0).r;
        if (!fresnel) {
            EXPECT_NEAR(v, 0.5 * 0.25, 1e-9);  // mirror ray with the transmit weight
        } else {
            EXPECT_NEAR(v, 1 * 0.25, 1e-9);  // R = 1, T = 0
        }
    }
}

TEST(Whitted, SpotLightLightsOnlyItsCone) {
    std::string yaml = std::string(kTopCamera) + R"(
lights: [{type: spot, position: [0, 2, 0], direction: [0, -1, 0], angle: 20, falloff: 0}]
objects:
  - {type: plane, material: {color: 1, ambient: 0, diffuse: 1}}
)";
    auto scene = scene_from(yaml);
    Image f = test::render_scene(*scene);
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            Point3 g = ground_point(*scene, x, y);
            double angle = std::atan2(std::hypot(g.x, g.z), 2) * 180 / kPi;
            Vector3 l = Point3(0, 2, 0) - g;
            if (angle < 19.5) {
                EXPECT_NEAR(f.at(x, y).r, l.y / length(l), 1e-9);
            } else if (angle > 20.5) {
                EXPECT_EQ(f.at(x, y).r, 0);
            }
        }
}

TEST(Whitted, AreaLightSoftensShadowEdges) {
    std::string base = std::string(kTopCamera) + R"(
lights: [{type: area, corner: [-1, 3, -1], u: [2, 0, 0], v: [0, 0, 2], samples: SAMPLES}]
objects:
  - {type: plane, material: {color: 1, ambient: 0, diffuse: 1}}
  - {type: disk, radius: 0.4, transform: [{translate: [0, 1, 0]}], material: {color: 0}}
)";
    auto with = [&](const std::string& n) {
        std::string s = base;
        s.replace(s.find("SAMPLES"), 7, n);
        return render_text(s);
    };
    Image hard = with("1"), soft = with("64");
    // Hard shadows have only two levels near the disk; soft ones have intermediate
    // values.
    int intermediate_soft = 0;
    for (size_t i = 0; i < soft.pixels.size(); ++i) {
        double h = hard.pixels[i].r, s = soft.pixels[i].r;
        (void)h;
        if (s > 0.05 && s < 0.9 * soft.pixels[0].r) ++intermediate_soft;
    }
    EXPECT_GT(intermediate_soft, 5);
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

TEST(Whitted, ATransparentBlockStandingOnAFloorShowsTheFloor) {
    // The block's bottom face coincides with the floor: rays through the block must meet
    // the floor, never slip under it to the (red) background.
    std::string yaml = R"(
version: 1
image: {width: 40, height: 40}
camera: {position: [0.2, 5, 0.3], look_at: [0, 0, 0], fov: 20}
render: {background: [1, 0, 0], max_depth: 6}
lights: [{type: directional, direction: [0, -1, 0]}]
objects:
  - {type: plane, material: {color: [0, 1, 0], ambient: 0, diffuse: 1}}
  - {type: box, min: [-2, 0, -2], max: [2, 1, 2], material: {color: 1, ambient: 0, diffuse: 0, transmit: 1, ior: 1.33}}
)";
    Image f = test::render_text(yaml);
    for (const auto& c : f.pixels) {
        EXPECT_EQ(c.r, 0);
        EXPECT_GT(c.g, 0.5);
    }
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// A coarse smooth icosphere (320 faces) against the sphere it approximates, lit from
// the side: without the terminator offset the flat triangles shadow each other in steps
// along the shadow line; with it (the default) the shadow line follows the smooth
// shading. Counted: the pixels lit on the analytic sphere but dark on the mesh.
double terminator_error(const std::string& integrator, const std::string& mode) {
    std::string head =
        "version: 1\nimage: {width: 160, height: 160}\n"
        "camera: {position: [0, 0, 4], look_at: [0, 0, 0], fov: 36}\n"
        "render: {integrator: " +
        integrator + ", shadow_terminator: " + mode +
        ", max_depth: 1, ambient: 0}\n"
        "lights: [{type: directional, direction: [-1, -0.2, -0.15]}]\n"
        "materials: {m: {color: 0.8, diffuse: 1, ambient: 0, specular: "
        "0}}\n";
    auto mesh =
        test::scene_from(head + "objects: [{type: mesh, file: " + test::source_dir() +
                         "/scenes/assets/icosphere.ply, material: m}]\n");
    auto sphere = test::scene_from(head + "objects: [{type: sphere, material: m}]\n");
    Image a = test::render_scene(*mesh), b = test::render_scene(*sphere);
    double sum = 0;
    int n = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            Ray r = mesh->camera().generate(x + 0.5, y + 0.5);
            ShapeHit h1, h2;
            if (!mesh->intersect(r, 0, kInfinity, &h1) ||
                !sphere->intersect(r, 0, kInfinity, &h2))
                continue;
            // Lit on the sphere, but dark on the mesh: its own triangles shadow it.
            sum += b.at(x, y).g > 0.05 && a.at(x, y).g < 0.25 * b.at(x, y).g;
            ++n;
        }
    EXPECT_GT(n, 2000);
    return sum;
}

// (The physically based integrators take no light from below a triangle's own plane,
// as pbrt and Mitsuba do, so a convex mesh cannot shadow itself there; the offset
// applies to their shadow rays all the same, for concave meshes.)
TEST(Whitted, TheShadowTerminatorOfASmoothMeshIsSmooth) {
    for (const char* integrator : {"whitted"}) {
        double off = terminator_error(integrator, "none");
        double on = terminator_error(integrator, "offset");
        EXPECT_GT(off, 20) << integrator;
        EXPECT_LT(on, 0.25 * off) << integrator << ": offset " << on << ", none " << off;
    }
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// A white disc's edge against black, seen head on: what each pixel should be is the
// fraction of it the disc covers.
const char* kEdge = R"(version: 1
image: {width: 48, height: 48}
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 20}
render: {max_depth: 1, ambient: 1, background: 0%s}
objects: [{type: disk, radius: 0.6, transform: [{rotate_x: 90}], material: {color: 1, ambient: 1, diffuse: 0, specular: 0}}]
)";

std::unique_ptr<Scene> edge_scene(const std::string& render_extra) {
    char buf[1024];
    std::snprintf(buf, sizeof buf, kEdge, render_extra.c_str());
    auto s = test::scene_from(buf);
    s->prepare();
    return s;
}

double rms_difference(const Image& a, const Image& b) {
    double sum = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        double d = a.pixels[i].g - b.pixels[i].g;
        sum += d * d;
    }
    return std::sqrt(sum / a.pixels.size());
}

TEST(WhittedAntialias, ApproachesTheCoverageOfEachPixel) {
    // The reference: 32x32 stratified samples per pixel.
    auto ref_scene = edge_scene(", samples: 1024, sampler: stratified");
    Image ref = render(*ref_scene);
    Image plain = render(*edge_scene(""));
    RenderStats st;
    Image adaptive = render(*edge_scene(", antialias: {threshold: 0.05, depth: 4}"), &st);
    double e_plain = rms_difference(plain, ref),
           e_adaptive = rms_difference(adaptive, ref);
    EXPECT_LT(e_adaptive, 0.25 * e_plain) << e_adaptive << " vs " << e_plain;
    // Only the edge's pixels are subdivided: far fewer rays than 16x16 per pixel.
    EXPECT_LT(st.rays.primary, uint64_t(48 * 48) * 20);
    EXPECT_GT(st.rays.primary, uint64_t(49 * 49));
}

TEST(WhittedAntialias, UniformSquaresAreNotSubdivided) {
    // Threshold 3 exceeds any difference of display values: corners only, one ray per
    // lattice corner of each 16-pixel tile.
    RenderStats st;
    Image im = render(*edge_scene(", antialias: {threshold: 3, depth: 4}"), &st);
    EXPECT_EQ(st.rays.primary, uint64_t(3 * 3) * 17 * 17);
    // Threshold 0 splits every square with any difference: more rays.
    RenderStats st0;
    render(*edge_scene(", antialias: {threshold: 0, depth: 4}"), &st0);
    EXPECT_GT(st0.rays.primary, st.rays.primary + 1000);
}

TEST(WhittedAntialias, IsTheSameOnEveryThreadCount) {
    auto s = edge_scene(", antialias: {threshold: 0.05, depth: 3}");
    Image one = test::render_scene(*s, "", 1), two = test::render_scene(*s, "", 2),
          many = test::render_scene(*s, "", 7);
    EXPECT_EQ(one.pixels, two.pixels);
    EXPECT_EQ(one.pixels, many.pixels);
}

TEST(WhittedAntialias, RefusesWhatItCannotDo) {
    // Both in the scene file: the loader reports it at the key.
    EXPECT_THROW(edge_scene(", antialias: {depth: 2}, samples: 4"), InputError);
    // Set after loading (as a library user may): the integrator refuses.
    auto s = edge_scene(", antialias: {depth: 2}");
    s->options.samples = 4;
    EXPECT_THROW(render(*s), InputError);
    auto t = edge_scene(", antialias: {depth: 2}");
    RenderRequest req;
    req.time_limit = 1;
    EXPECT_THROW(render_film(*t, req), InputError);
    req = {};
    req.aovs = kAovAlbedo;
    EXPECT_THROW(render_film(*t, req), InputError);
}

}  // namespace
}  // namespace snell
