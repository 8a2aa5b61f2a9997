// Every class of scene error: a message with file:line:column, what was expected and
// what was found; nothing is built.
#include "snell/io/scene_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "snell/image/image_io.h"
#include "snell/io/scene_error.h"
#include "test_util.h"

namespace snell {
namespace {

using test::load_error;

const std::string kHead = R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
)";

// The error names `line:column` and contains every fragment.
void expect_error(const std::string& yaml, int line, int column,
                  std::initializer_list<std::string> fragments) {
    std::string e = load_error(yaml);
    ASSERT_FALSE(e.empty()) << "no error for:\n" << yaml;
    std::string where = line == 0 ? "test.yaml: error: "
                                  : "test.yaml:" + std::to_string(line) + ":" +
                                        std::to_string(column) + ": error: ";
    EXPECT_EQ(e.rfind(where, 0), 0u) << e;
    for (const auto& f : fragments)
        EXPECT_NE(e.find(f), std::string::npos) << e << "\nlacks: " << f;
}

TEST(SceneLoader, LoadsAValidSceneWithDefaults) {
    auto s = test::scene_from(kHead + "objects: [{type: sphere}]\n");
    EXPECT_EQ(s->options.width, 640);
    EXPECT_EQ(s->options.max_depth, 5);
    EXPECT_DOUBLE_EQ(s->options.min_strength, 0.01);
    EXPECT_DOUBLE_EQ(s->options.shadow_cutoff, 0.02);
    EXPECT_EQ(s->options.accelerator, "bvh");
    EXPECT_DOUBLE_EQ(s->camera_desc.fov, 60);
    EXPECT_EQ(s->shapes().size(), 1u);
}

TEST(SceneLoader, JsonIsYamlToo) {
    auto s = test::scene_from(
        R"({"version": 1, "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
      "objects": [{"type": "sphere", "radius": 2}]})");
    EXPECT_EQ(s->shapes().size(), 1u);
}

TEST(SceneLoader, YamlSyntaxErrors) {
    expect_error(kHead + "objects: [{type: sphere\n", 4, 1, {"invalid YAML"});
    expect_error("version: 1\ncamera: {position: [0, 0, 5]\n  look_at: [0,0,0]}\n", 3, 3,
                 {"invalid YAML"});
}

TEST(SceneLoader, UnknownKeysSuggestTheNearestName) {
    expect_error(kHead + "objects: [{type: sphere, radus: 2}]\n", 3, 26,
                 {"unknown key 'radus'", "did you mean 'radius'"});
    expect_error(kHead + "rendr: {}\n", 3, 1,
                 {"unknown key 'rendr'", "did you mean 'render'"});
    expect_error(kHead + "materials: {m: {colour: 1}}\n", 3, 17,
                 {"unknown key 'colour'", "'color'"});
}

TEST(SceneLoader, UnknownTypesSuggestTheNearestName) {
    expect_error(kHead + "objects: [{type: sphre}]\n", 3, 18,
                 {"unknown object type 'sphre'", "did you mean 'sphere'"});
    expect_error(kHead + "lights: [{type: pont, position: [0, 0, 0]}]\n", 3, 17,
                 {"expected one of point", "'pont'", "did you mean 'point'"});
    expect_error(kHead + "render: {accelerator: bhv}\n", 3, 23,
                 {"'bhv'", "did you mean 'bvh'"});
}

TEST(SceneLoader, TheShadowTerminatorSwitch) {
    EXPECT_TRUE(test::scene_from(kHead)->options.terminator_offset);
    EXPECT_FALSE(test::scene_from(kHead + "render: {shadow_terminator: none}\n")
                     ->options.terminator_offset);
    expect_error(kHead + "render: {shadow_terminator: hanika}\n", 3, 29,
                 {"expected one of offset, none", "'hanika'"});
}

TEST(SceneLoader, ExposureAndToneCurve) {
    auto s = test::scene_from(kHead + "render: {exposure: -1.5, tonemap: filmic}\n");
    EXPECT_EQ(s->options.exposure, -1.5);
    EXPECT_EQ(s->options.tonemap, "filmic");
    EXPECT_EQ(test::scene_from(kHead)->options.tonemap, "clamp");
    expect_error(kHead + "render: {tonemap: aces}\n", 3, 19, {"reinhard", "filmic"});
    expect_error(kHead + "render: {exposure: 100}\n", 3, 20, {"[-64, 64]"});
}

TEST(SceneLoader, HexColoursAreSrgb) {
    auto s = test::scene_from(kHead +
                              "materials: {m: {specular_color: '#ff8000'}, n: "
                              "{specular_color: '#FFF'}}\nobjects: [{type: sphere, "
                              "material: m}, {type: sphere, material: n}]\n");
    ASSERT_EQ(s->materials.size(), 2u);
    for (const auto& m : s->materials) {
        Color c = m->chapter.specular_color;
        if (c.g > 0.5) {
            EXPECT_EQ(c, Color(1));
        } else {
            EXPECT_DOUBLE_EQ(c.r, 1);
            EXPECT_NEAR(c.g, 0.2158605, 1e-6);  // sRGB 128/255 decoded
            EXPECT_DOUBLE_EQ(c.b, 0);
        }
    }
    expect_error(kHead + "materials: {m: {specular_color: '#ff80'}}\n", 3, 33,
                 {"'#rrggbb' or '#rgb'", "'#ff80'"});
    expect_error(kHead + "materials: {m: {specular_color: red}}\n", 3, 33,
                 {"[r, g, b] (linear), a number (grey) or '#rrggbb' (sRGB)", "'red'"});
}

TEST(SceneLoader, WrongValueTypes) {
    expect_error(kHead + "objects: [{type: sphere, radius: big}]\n", 3, 34,
                 {"sphere.radius: expected a number, found 'big'"});
    expect_error(kHead + "objects: [{type: sphere, center: [1, 2]}]\n", 3, 34,
                 {"expected a list of 3 numbers", "a list of 2"});
    expect_error(kHead + "image: {width: 10.5}\n", 3, 16,
                 {"expected an integer", "'10.5'"});
    expect_error(kHead + "materials: {m: {fresnel: maybe}}\n", 3, 26,
                 {"expected true or false"});
    expect_error(kHead + "objects: {type: sphere}\n", 3, 10,
                 {"objects: expected a list"});
}

TEST(SceneLoader, NegativeOrZeroSizes) {
    expect_error(kHead + "objects: [{type: sphere, radius: -1}]\n", 3, 34,
                 {"expected a number > 0", "'-1'"});
    expect_error(kHead + "objects: [{type: sphere, radius: 0}]\n", 3, 34,
                 {"expected a number > 0"});
    expect_error(kHead + "objects: [{type: box, min: [0, 0, 0], max: [1, 0, 1]}]\n", 3,
                 44, {"zero or negative size"});
    expect_error(kHead + "objects: [{type: cylinder, height: 0}]\n", 3, 36, {"> 0"});
    expect_error(kHead + "objects: [{type: sphere, transform: [{scale: [1, 0, 1]}]}]\n",
                 3, 46, {"zero scale"});
    expect_error(
        kHead + "objects: [{type: triangle, vertices: [[0,0,0],[1,1,1],[2,2,2]]}]\n", 3,
        38, {"degenerate"});
}

TEST(SceneLoader, NanAndInfinity) {
    expect_error(kHead + "objects: [{type: sphere, radius: .nan}]\n", 3, 34,
                 {"finite number", "'.nan'"});
    expect_error(kHead + "objects: [{type: sphere, center: [0, .inf, 0]}]\n", 3, 38,
                 {"finite number"});
    // Finite, but a NaN view direction once it is normalized.
    expect_error(
        "version: 1\ncamera: {position: [0, 0, 1e308], look_at: [0, 0, -1e308]}\n", 2, 27,
        {"magnitude at most 1e30", "'1e308'"});
}

TEST(SceneLoader, MissingAndUnreadableFilesAreNamed) {
    expect_error(kHead + "objects: [{type: mesh, file: no_such.ply}]\n", 3, 30,
                 {"no_such.ply", "cannot open"});
    expect_error(kHead + "objects: [{type: mesh, file: no_such.obj}]\n", 3, 30,
                 {"no_such.obj"});
    expect_error(kHead + "materials: {m: {color: {type: image, file: missing.png}}}\n", 3,
                 44, {"missing.png", "no such file"});
    expect_error(kHead + "include: [nothing_here.yaml]\n", 3, 11, {"nothing_here.yaml"});
    expect_error(kHead + "objects: [{type: mesh, file: mesh.stl}]\n", 3, 30,
                 {"unsupported mesh format '.stl'"});
    expect_error(kHead + "materials: {m: {color: {type: image, file: zero.hdr}}}\n", 3,
                 44, {"zero.hdr", "no pixels"});
}

TEST(SceneLoader, MeshIndicesOutOfRange) {
    expect_error(kHead +
                     "objects: [{type: mesh, positions: [[0,0,0],[1,0,0],[0,1,0]], "
                     "indices: [[0, 1, 3]]}]\n",
                 3, 79, {"index 3 is out of range", "3 positions"});
    expect_error(kHead +
                     "objects: [{type: mesh, positions: [[0,0,0],[1,0,0],[0,1,0]], "
                     "indices: [[0, -1, 2]]}]\n",
                 3, 76, {"out of range"});
    expect_error(kHead + "objects: [{type: mesh, file: bad_index.ply}]\n", 3, 30,
                 {"bad_index.ply", "names vertex 7", "3 vertices"});
    expect_error(kHead + "objects: [{type: mesh, file: bad_normal.obj}]\n", 3, 30,
                 {"bad_normal.obj", "names normal 5", "has 1"});
    expect_error(kHead + "objects: [{type: mesh, file: bad_texcoord.obj}]\n", 3, 30,
                 {"bad_texcoord.obj", "names texture coordinate 9", "has 1"});
}

TEST(SceneLoader, CsgChildWithoutASolid) {
    expect_error(kHead +
                     "definitions: {nothing: {type: group, children: []}}\n"
                     "objects: [{type: difference, children: [{type: sphere}, "
                     "{type: instance, of: nothing}]}]\n",
                 4, 57, {"holds no solid"});
}

TEST(SceneLoader, UndefinedNames) {
    expect_error(
        kHead + "materials: {glass: {}}\nobjects: [{type: sphere, material: glas}]\n", 4,
        36, {"undefined material 'glas'", "did you mean 'glass'"});
    expect_error(
        kHead +
            "definitions: {tree: {type: sphere}}\nobjects: [{type: instance, of: tre}]\n",
        4, 32, {"undefined definition 'tre'", "did you mean 'tree'"});
}

TEST(SceneLoader, IncludeLoopsAreReported) {
    // tests/data/loop_a.yaml includes loop_b.yaml, which includes loop_a.yaml.
    std::string path = test::source_dir() + "/tests/data/loop_a.yaml";
    try {
        load_scene_file(path);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("loop_b.yaml:2:"), std::string::npos) << m;
        EXPECT_NE(m.find("include loop"), std::string::npos) << m;
    }
}

TEST(SceneLoader, IncludesMergeBeforeTheFilesOwnEntries) {
    auto s = load_scene_file(test::source_dir() + "/tests/data/includer.yaml");
    EXPECT_EQ(s->options.max_depth, 3);  // from the included file
    EXPECT_EQ(s->options.samples, 2);    // the includer overrides...
    EXPECT_EQ(s->shapes().size(), 2u);   // ...and adds to the objects
    EXPECT_EQ(s->lights.size(), 1u);
}

// 30 anchors, each a group of two aliases of the one before: 2^30 objects from a 2 KB
// file. Counted before anything is built, so the error comes at once.
TEST(SceneLoader, AliasBombsAreBoundedBeforeBuilding) {
    std::string in_objects = kHead + "objects:\n  - &a0 {type: sphere}\n";
    std::string in_definitions = kHead + "definitions:\n  d0: &a0 {type: sphere}\n";
    for (int i = 1; i <= 30; ++i) {
        std::string group = "{type: group, children: [*a" + std::to_string(i - 1) +
                            ", *a" + std::to_string(i - 1) + "]}\n";
        in_objects += "  - &a" + std::to_string(i) + " " + group;
        in_definitions +=
            "  d" + std::to_string(i) + ": &a" + std::to_string(i) + " " + group;
    }
    in_definitions += "objects: [{type: instance, of: d30}]\n";
    // a0..a21 hold 2^22 - 1 + 22 objects: a21 (line 25) passes the limit.
    expect_error(in_objects, 25, 5,
                 {"expands to more than 4194304 objects", "instances"});
    expect_error(in_definitions, 34, 8, {"expands to more than 4194304 objects"});
    // Sharing through aliases below the limit is fine.
    EXPECT_EQ(load_error(kHead + "objects:\n  - &a {type: sphere}\n  - {type: group, "
                                 "children: [*a, *a, *a]}\n"),
              "");
}

TEST(SceneLoader, InstanceLoops) {
    expect_error(
        kHead +
            "definitions: {a: {type: group, children: [{type: instance, of: a}]}}\n"
            "objects: [{type: instance, of: a}]\n",
        3, 64, {"instance loop"});
}

TEST(SceneLoader, WrongVersion) {
    expect_error("version: 2\ncamera: {position: [0,0,5], look_at: [0,0,0]}\n", 1, 10,
                 {"unsupported version '2'"});
    expect_error("camera: {position: [0,0,5], look_at: [0,0,0]}\n", 1, 1,
                 {"missing required key 'version'"});
}

TEST(SceneLoader, DegenerateCameras) {
    expect_error("version: 1\ncamera: {position: [1, 2, 3], look_at: [1, 2, 3]}\n", 2, 9,
                 {"look_at equals position"});
    expect_error("version: 1\ncamera: {position: [0, 5, 0], look_at: [0, 0, 0]}\n", 2, 9,
                 {"up is parallel to the view direction"});
    expect_error(
        "version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 180}\n", 2,
        56, {"(0, 180)"});
    expect_error("version: 1\ncamera: {position: [0, 0, 5]}\n", 2, 9,
                 {"missing required key 'look_at'"});
    expect_error("version: 1\n", 0, 0, {"the scene has no camera"});
}

TEST(SceneLoader, AbsurdImageSizesAreRejectedBeforeAllocating) {
    expect_error(kHead + "image: {width: 60000, height: 60000}\n", 3, 8,
                 {"larger than the limit"});
    expect_error(kHead + "image: {width: 0}\n", 3, 16, {"in [1, 65536]"});
    expect_error(kHead + "image: {width: 100000000000}\n", 3, 16, {"in [1, 65536]"});
}

TEST(SceneLoader, DeeplyNestedInputIsRejectedWithAMessage) {
    // YAML nesting far past any sane scene: yaml-cpp's depth guard, reported by us.
    std::string deep =
        kHead + "objects: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
    std::string e = load_error(deep);
    EXPECT_NE(e.find("test.yaml:"), std::string::npos) << e;
    EXPECT_NE(e.find("nests too deeply"), std::string::npos) << e;
    // Groups nested deeper than the object limit.
    std::string groups = kHead + "objects:\n";
    std::string obj = "{type: sphere}";
    for (int i = 0; i < 140; ++i) obj = "{type: group, children: [" + obj + "]}";
    e = load_error(groups + "  - " + obj + "\n");
    EXPECT_NE(e.find("nest deeper than 128 levels"), std::string::npos) << e;
}

TEST(SceneLoader, OrthographicCamerasAndSpotConesAreChecked) {
    expect_error(
        "version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0], "
        "projection: orthographic, aperture: 0.1}\n",
        2, 87, {"orthographic camera has no lens"});
    expect_error(
        "version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0], "
        "projection: fisheye}\n",
        2, 63, {"fisheye"});
    expect_error(kHead +
                     "lights: [{type: spot, position: [0, 1, 0], direction: [0, -1, 0], "
                     "angle: 20, inner_angle: 30}]\n",
                 3, 91, {"no larger than 'angle'"});
    expect_error(kHead +
                     "lights: [{type: spot, position: [0, 1, 0], direction: [0, -1, 0], "
                     "falloff: 2, inner_angle: 10}]\n",
                 3, 76, {"either 'falloff' or 'inner_angle'"});
}

TEST(SceneLoader, PhotonMappingKeysAreChecked) {
    expect_error(kHead + "render: {integrator: sppm, photons: 0}\n", 3, 37, {"photons"});
    expect_error(kHead + "render: {integrator: sppm, photon_radius: -1}\n", 3, 43,
                 {"photon_radius"});
}

TEST(SceneLoader, PhysicallyBasedKeysAreChecked) {
    const std::string path = kHead + "render: {integrator: path}\n";
    expect_error(path +
                     "objects: [{type: sphere, material: {type: conductor, roughness: "
                     "-0.1}}]\n",
                 4, 65, {"roughness", ">= 0"});
    expect_error(
        path + "objects: [{type: sphere, material: {type: dielectric, ior: 0.8}}]\n", 4,
        60, {"index of refraction >= 1", "0.8"});
    expect_error(
        path + "objects: [{type: sphere, material: {type: plastic, ior: 0.5}}]\n", 4, 57,
        {"index of refraction >= 1"});
    expect_error(
        path + "objects: [{type: sphere, material: {type: conductor, metal: Pt}}]\n", 4,
        61, {"expected one of", "Au"});
    expect_error(path + "objects: [{type: sphere, material: {type: difuse}}]\n", 4, 43,
                 {"did you mean 'diffuse'"});
    expect_error(path +
                     "objects: [{type: sphere, material: {type: principled, metallic: "
                     "2}}]\n",
                 4, 65, {"metallic", "[0, 1]"});
    expect_error(
        path + "objects: [{type: sphere, material: {type: mix, materials: [a]}}]\n", 4,
        59, {"two material names"});
    expect_error(path + "materials: {a: {type: mix, materials: [a, a]}}\n", 4, 40,
                 {"material loop"});
    expect_error(path +
                     "objects: [{type: sphere, material: {type: conductor, distribution: "
                     "phong}}]\n",
                 4, 68, {"expected one of", "beckmann"});
    expect_error(path +
                     "objects: [{type: sphere, material: {type: principled, clearcoat: "
                     "2}}]\n",
                 4, 66, {"clearcoat", "[0, 1]"});
    expect_error(path +
                     "objects: [{type: sphere, material: {type: coated_conductor, metal: "
                     "Au, reflectance: 0.5}}]\n",
                 4, 85, {"give 'reflectance' or the index, not both"});
    expect_error(
        path +
            "objects: [{type: sphere, material: {type: coated_diffuse, max_depth: 0}}]\n",
        4, 70, {"max_depth", "[1, 1000]"});
    expect_error(path + "lights: [{type: environment, file: missing.exr}]\n", 4, 36,
                 {"environment.file", "missing.exr"});
    expect_error(path +
                     "lights: [{type: environment, file: blue_white.png, mapping: "
                     "equal_area}]\n",
                 4, 61, {"an equal-area map is a square image, not 2x1"});
    expect_error(
        path + "lights: [{type: environment, transform: [{scale: [1, 2, 1]}]}]\n", 4, 41,
        {"environment.transform", "keep angles"});
    expect_error(kHead + "render: {integrator: path, filter: sinc}\n", 3, 36,
                 {"expected one of", "mitchell"});
    expect_error(kHead + "render: {sampler: halton}\n", 3, 19, {"sobol"});
    expect_error(
        "version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0], shutter: "
        "[1, 0]}\n",
        2, 60, {"closes before it opens"});
    // A key given twice in one mapping: both places named.
    expect_error(kHead + "camera: {fov: 40}\n", 3, 1,
                 {"'camera' appears twice", "line 2, column 1"});
    expect_error(kHead + "objects: [{type: sphere, radius: 1, radius: 2}]\n", 3, 37,
                 {"'radius' appears twice", "column 26"});
    // The chapter's attenuation has no place in light transport.
    expect_error(path +
                     "lights: [{type: point, position: [0, 1, 0], attenuation: [1, 0.1, "
                     "0]}]\n",
                 4, 58, {"attenuation", "inverse-square"});
    // Under Whitted it still loads; asking for a path tracer later reports its place.
    auto s = test::scene_from(kHead +
                              "lights: [{type: point, position: [0, 1, 0], attenuation: "
                              "[1, 0.1, 0]}]\nobjects: [{type: sphere}]\n");
    s->options.integrator = "path";
    try {
        s->prepare();
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("test.yaml:3:58: error: attenuation"),
                  std::string::npos)
            << e.what();
    }
}

TEST(SceneLoader, MovingObjectsAreChecked) {
    expect_error(
        kHead + "objects: [{type: sphere, keyframes: [{time: 1}, {time: 0.5}]}]\n", 3, 49,
        {"times must increase"});
    expect_error(kHead + "objects: [{type: sphere, keyframes: 3}]\n", 3, 37,
                 {"list of {time, transform}"});
    expect_error(kHead +
                     "objects: [{type: union, children: [{type: sphere, transform_end: "
                     "[{translate: [1, 0, 0]}]}]}]\n",
                 3, 66, {"CSG child cannot move"});
    auto s = test::scene_from(
        kHead + "objects: [{type: sphere, transform_end: [{translate: [1, 0, 0]}]}]\n");
    EXPECT_EQ(std::string(s->shapes()[0]->type_name()), "moving instance");
}

TEST(SceneLoader, GroupsComposeTransformsAndInheritMaterials) {
    auto s = test::scene_from(kHead + R"(
materials: {red: {color: [1, 0, 0]}, blue: {color: [0, 0, 1]}}
objects:
  - type: group
    bounds: none
    material: red
    transform: [{translate: [10, 0, 0]}]
    children:
      - {type: sphere, transform: [{scale: 2}]}
      - {type: sphere, material: blue}
)");
    ASSERT_EQ(s->shapes().size(), 2u);
    Bounds3 a = s->shapes()[0]->bounds(0), b = s->shapes()[1]->bounds(0);
    EXPECT_NEAR(a.lo.x, 8, 1e-12);  // scaled first, then translated
    EXPECT_NEAR(a.hi.x, 12, 1e-12);
    EXPECT_NEAR(b.lo.x, 9, 1e-12);
    EXPECT_EQ(s->shapes()[0]->material->name, "red");
    EXPECT_EQ(s->shapes()[1]->material->name, "blue");
}

TEST(SceneLoader, TransformStepsApplyFirstToLast) {
    auto s = test::scene_from(kHead + R"(
objects:
  - {type: sphere, radius: 1, transform: [{translate: [1, 0, 0]}, {rotate_y: 90}]}
)");
    // +x translated, then rotated about y by 90: to -z.
    Bounds3 b = s->shapes()[0]->bounds(0);
    Point3 c = b.centroid();
    EXPECT_NEAR(c.x, 0, 1e-12);
    EXPECT_NEAR(c.z, -1, 1e-12);
}

TEST(SceneLoader, ObjMeshWithMtlColours) {
    auto s = test::scene_from(kHead + "objects: [{type: mesh, file: two_quads.obj}]\n");
    ASSERT_EQ(s->shapes().size(), 1u);
    EXPECT_EQ(s->triangle_count(), 4u);
    s->prepare();
    // Left quad red, right quad green (MTL Kd).
    for (auto [x, expect] :
         {std::pair{-0.5, Color(1, 0, 0)}, std::pair{0.5, Color(0, 1, 0)}}) {
        Ray r(Point3(x, 0.5, 5), Vector3(0, 0, -1));
        ShapeHit h;
        ASSERT_TRUE(s->intersect(r, 0, kInfinity, &h));
        IsectPoint i;
        s->fill(r, h, &i);
        EXPECT_EQ(i.material->chapter.color->evaluate(i), expect);
    }
}

// The colour a ray down the z axis at (x, y) sees on the scene's surface.
Color surface_colour(Scene& s, double x, double y) {
    Ray r(Point3(x, y, 5), Vector3(0, 0, -1));
    ShapeHit h;
    EXPECT_TRUE(s.intersect(r, 0, kInfinity, &h));
    IsectPoint i;
    s.fill(r, h, &i);
    return i.material->chapter.color->evaluate(i);
}

// The scene's material on a mesh wins over the file's MTL colours (an MTL Kd once
// replaced an image texture the scene gave).
TEST(SceneLoader, TheScenesMaterialWinsOverTheMtl) {
    auto s = test::scene_from(
        kHead +
        "objects: [{type: mesh, file: two_quads.obj, material: {color: {type: "
        "image, file: blue_white.png}}}]\n");
    s->prepare();
    Color left = surface_colour(*s, -0.5, 0.5), right = surface_colour(*s, 0.5, 0.5);
    EXPECT_NE(left, Color(1, 0, 0));
    EXPECT_NE(right, Color(0, 1, 0));
    EXPECT_GT(left.b, 0.5);  // the image's colours, not the MTL's
}

// map_Kd is an image texture, decoded from sRGB, winning over Kd.
TEST(SceneLoader, MtlImageMapsAreTextures) {
    auto s =
        test::scene_from(kHead + "objects: [{type: mesh, file: textured_quad.obj}]\n");
    s->prepare();
    // Texel centres of the 2x1 map: u = 0.25 blue, u = 0.75 white.
    EXPECT_EQ(surface_colour(*s, 0.25, 0.5), Color(0, 0, 1));
    EXPECT_EQ(surface_colour(*s, 0.75, 0.5), Color(1, 1, 1));
}

// The other MTL maps: map_Kd's -o moves the lookup; map_Ke is the emission (the map
// alone without a Ke); map_d cuts the surface (a hit kept with the map's mean: 1/3 on
// blue texels, always on white ones); norm is the normal map; maps snell does not read
// (map_Ks, bump) are named in a warning at the mesh's `file`.
TEST(SceneLoader, MtlEmissionDissolveAndNormalMaps) {
    auto s =
        test::scene_from(kHead + "objects: [{type: mesh, file: mapped_quads.obj}]\n");
    s->prepare();
    auto hit = [&](double x, double y, IsectPoint* i) {
        Ray r(Point3(x, y, 5), Vector3(0, 0, -1));
        ShapeHit h;
        if (!s->intersect(r, 0, kInfinity, &h)) return false;
        s->fill(r, h, i);
        return true;
    };
    IsectPoint i;
    ASSERT_TRUE(hit(-0.25, 0.5, &i));  // decal, u = 0.75: white, opaque
    EXPECT_EQ(i.material->chapter.color->evaluate(i), Color(0, 0, 1));  // -o 0.5: blue
    EXPECT_TRUE(i.material->alpha_mask != nullptr);
    int kept = 0;
    for (int k = 0; k < 3000; ++k)
        kept += hit(-0.75 + 1e-5 * k / 3000, 0.2 + 1e-4 * k, &i);
    EXPECT_NEAR(kept / 3000.0, 1.0 / 3, 0.04);  // u = 0.25: blue texels, alpha 1/3
    ASSERT_TRUE(hit(0.25, 0.5, &i));            // glow, u = 0.25: the blue texel
    ASSERT_TRUE(i.material->emission != nullptr);
    EXPECT_EQ(i.material->emission->evaluate(i), Color(0, 0, 1));
    EXPECT_TRUE(i.material->normal_map != nullptr);
    int warned = 0;
    for (const std::string& w : s->warnings)
        warned += w.find("test.yaml:") == 0 && (w.find("map_Ks is not read") != w.npos ||
                                                w.find("bump is not read") != w.npos);
    EXPECT_EQ(warned, 2);
}

// An image texture's scale, inversion, uv scale and offset and encoding, as pbrt-v4's
// imagemap has them: max(0, invert ? 1 - k c : k c), c read at (su u + du, sv v + dv);
// 8-bit values decoded as sRGB, as plain numbers, or by a power law.
TEST(SceneLoader, ImageTexturesScaleInvertAndMapTheirUv) {
    std::string dir = test::temp_dir();
    Image grey(2, 2);
    for (Color& c : grey.pixels) c = Color(0.2);
    write_image(grey, dir + "/grey.png");
    auto colour = [&](const std::string& tex, double x, double y) {
        auto s = test::scene_from(kHead +
                                  "objects: [{type: mesh, file: textured_quad.obj, "
                                  "material: {color: " +
                                  tex + "}}]\n");
        s->prepare();
        return surface_colour(*s, x, y);
    };
    const std::string bw = "{type: image, file: blue_white.png";  // blue | white
    EXPECT_EQ(colour(bw + ", scale: 0.5}", 0.25, 0.5), Color(0, 0, 0.5));
    EXPECT_EQ(colour(bw + ", invert: true}", 0.25, 0.5), Color(1, 1, 0));
    EXPECT_EQ(colour(bw + ", scale: 2, invert: true}", 0.75, 0.5), Color(0));  // clamped
    EXPECT_EQ(colour(bw + ", uv_offset: [0.5, 0]}", 0.25, 0.5), Color(1));
    EXPECT_EQ(colour(bw + ", uv_scale: [2, 1]}", 0.375, 0.5), Color(1));        // u 0.75
    EXPECT_EQ(colour(bw + ", uv_scale: [2, 1]}", 0.625, 0.5), Color(0, 0, 1));  // u 1.25
    std::string g = "{type: image, file: " + dir + "/grey.png";
    double byte = std::round(255 * srgb_encode(0.2)) / 255;
    EXPECT_NEAR(colour(g + "}", 0.5, 0.5).g, srgb_decode(byte), 1e-6);
    EXPECT_NEAR(colour(g + ", encoding: linear}", 0.5, 0.5).g, byte, 1e-6);
    EXPECT_NEAR(colour(g + ", encoding: gamma 2.2}", 0.5, 0.5).g, std::pow(byte, 2.2),
                1e-6);
    EXPECT_NE(test::load_error(kHead + "objects: [{type: sphere, material: {color: " + g +
                               ", encoding: gamma x}}}]\n")
                  .find("expected 'gamma G'"),
              std::string::npos);
    EXPECT_NE(test::load_error(kHead + "objects: [{type: sphere, material: {color: " +
                               bw + ", uv_scale: 2}}}]\n")
                  .find("expected two numbers [u, v]"),
              std::string::npos);
    // Checks in uv (pbrt-v4's 2D checkerboard), mixes and products of textures.
    const std::string uv =
        "{type: checker, space: uv, a: [1, 0, 0], b: [0, 0, 1], uv_scale: [2, 2], "
        "uv_offset: [0, 0.5]";
    EXPECT_EQ(colour(uv + "}", 0.25, 0.5), Color(0, 0, 1));  // floor(0.5) + floor(1.5)
    EXPECT_EQ(colour(uv + "}", 0.75, 0.5), Color(1, 0, 0));
    EXPECT_EQ(colour(uv + "}", 0.75, 0.1), Color(0, 0, 1));
    EXPECT_EQ(colour("{type: mix, a: [1, 0, 0], b: [0, 0, 1], amount: 0.25}", 0.5, 0.5),
              Color(0.75, 0, 0.25));
    EXPECT_EQ(colour("{type: mix, a: 0, b: 1, amount: " + uv + "}}", 0.25, 0.5),
              Color(1.0 / 3));  // the checker's blue, read as the mean of its channels
    EXPECT_EQ(colour("{type: product, a: [1, 0.5, 0.25], b: " + bw + "}}", 0.25, 0.5),
              Color(0, 0, 0.25));
}

// The MTL illumination models as the chapter's terms: a highlight (illum 2), a mirror
// (3), glass of index Ni (7, with Fresnel), and a dissolve tinted by Tf.
TEST(SceneLoader, MtlIlluminationModelsBecomeTheChaptersTerms) {
    std::string dir = test::temp_dir();
    std::ofstream(dir + "/models.mtl")
        << "newmtl shiny\nKd 0.5 0.5 0.5\nKs 0.3 0.3 0.3\nNs 80\nillum 2\n"
           "newmtl mirror\nKd 0 0 0\nKs 0.9 0.8 0.7\nillum 3\n"
           "newmtl glass\nKd 0 0 0\nKs 1 1 1\nNi 1.5\nillum 7\n"
           "newmtl veil\nKd 1 1 1\nd 0.25\nTf 1 0.5 0.5\n";
    std::ofstream obj(dir + "/models.obj");
    obj << "mtllib models.mtl\n";
    for (int q = 0; q < 4; ++q) {
        double x = q * 2;
        obj << "v " << x << " 0 0\nv " << x + 1 << " 0 0\nv " << x + 1 << " 1 0\nv " << x
            << " 1 0\n";
    }
    const char* names[] = {"shiny", "mirror", "glass", "veil"};
    for (int q = 0; q < 4; ++q)
        obj << "usemtl " << names[q] << "\nf " << 4 * q + 1 << " " << 4 * q + 2 << " "
            << 4 * q + 3 << " " << 4 * q + 4 << "\n";
    obj.close();
    auto s = test::scene_from(kHead + "objects: [{type: mesh, file: " + dir +
                              "/models.obj}]\n");
    s->prepare();
    auto material_at = [&](double x) {
        Ray r(Point3(x, 0.5, 5), Vector3(0, 0, -1));
        ShapeHit h;
        EXPECT_TRUE(s->intersect(r, 0, kInfinity, &h));
        IsectPoint i;
        s->fill(r, h, &i);
        return i.material->chapter;
    };
    // MTL numbers arrive as tinyobjloader's floats.
    auto near = [](const Color& a, const Color& b) {
        return std::abs(a.r - b.r) < 1e-6 && std::abs(a.g - b.g) < 1e-6 &&
               std::abs(a.b - b.b) < 1e-6;
    };
    ChapterModel shiny = material_at(0.5), mirror = material_at(2.5),
                 glass = material_at(4.5), veil = material_at(6.5);
    EXPECT_EQ(shiny.specular, 1);
    EXPECT_TRUE(near(shiny.specular_color, Color(0.3)));
    EXPECT_EQ(shiny.shininess, 80);
    EXPECT_TRUE(shiny.reflect.is_black());
    EXPECT_TRUE(near(mirror.reflect, Color(0.9, 0.8, 0.7)));
    EXPECT_FALSE(mirror.transmissive());
    EXPECT_TRUE(glass.transmissive());
    EXPECT_NEAR(glass.ior, 1.5, 1e-6);
    EXPECT_TRUE(glass.fresnel);
    EXPECT_TRUE(near(veil.transmit, Color(0.75, 0.375, 0.375)));
    EXPECT_EQ(veil.ior, 1);  // a dissolve does not bend light
    EXPECT_NEAR(veil.opacity, 0.25, 1e-6);
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// A material's alpha cuts analytic shapes out as it does meshes: rays go on through the
// holes to what lies behind; a CSG child stays solid, with a warning.
TEST(SceneLoader, AlphaCutsAnalyticShapesOut) {
    auto scene = test::scene_from(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [0, 0, 5]}]
materials:
  # Checks in uv (u the azimuth, v the height): alpha 1 in half of them; with 7 in u,
  # the points a ray meets in front and at the back share a check's parity.
  holes: {type: diffuse, alpha: {type: checker, space: uv, a: 1, b: 0, uv_scale: [7, 4]}}
objects:
  - {type: sphere, radius: 1, material: {type: diffuse, alpha: 0}}
  - {type: sphere, material: holes, transform: [{translate: [0, 0, -3]}]}
  - {type: box, transform: [{translate: [0, 0, -10]}]}
  - type: difference
    material: {type: diffuse, alpha: 0}
    children: [{type: sphere, center: [9, 0, 0]}, {type: box, min: [9, 0, 0], max: [11, 1, 1]}]
)");
    ASSERT_TRUE(scene->prepare());
    ShapeHit h;
    // Through the invisible sphere to the box behind it (its face at z = -9).
    ASSERT_TRUE(
        scene->intersect(Ray(Point3(0, 0, 5), Vector3(0, 0, -1)), 0, kInfinity, &h));
    EXPECT_NEAR(h.t, 14, 1e-9);
    // Across the checked sphere: some rays stop on it, others pass through its holes
    // (in front and at the back) to the box; each stops where the checker's alpha is 1.
    int stopped = 0, passed = 0;
    for (int i = 0; i < 64; ++i) {
        double x = -0.9 + 1.8 * i / 63;
        Ray r(Point3(x, 0.1, 5), Vector3(0, 0, -1));
        ASSERT_TRUE(scene->intersect(r, 0, kInfinity, &h));
        if (h.t < 9) {
            ++stopped;
            IsectPoint at;
            scene->fill(r, h, &at);
            EXPECT_GE(at.material->alpha_mask->alpha.evaluate(at), 1);
        } else {
            ++passed;
        }
    }
    EXPECT_GT(stopped, 4);
    EXPECT_GT(passed, 4);
    bool warned = false;
    for (const std::string& w : scene->warnings)
        warned = warned || w.find("CSG child is not cut out") != std::string::npos;
    EXPECT_TRUE(warned);
    // With holes it bounds nothing, so it cannot hold a medium.
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {fog: {sigma_s: 1}}
objects:
  - {type: sphere, interior: fog, material: {type: dielectric, alpha: 0.5}}
)")
                  .find("test.yaml:5:30: error: interior: this sphere is cut out"),
              std::string::npos);
}

}  // namespace
}  // namespace snell
