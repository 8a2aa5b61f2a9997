// pbrt-v4 files as scenes: the tokenizer and parameter lists, the graphics state,
// handedness (what pbrt shows on the right must be on the right), the mapping of
// cameras, materials, lights and shapes, and located errors.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "snell/camera/lens_system.h"
#include "snell/image/image_io.h"
#include "snell/io/pbrt_scene.h"
#include "snell/io/scene_error.h"
#include "snell/io/scene_loader.h"
#include "snell/media/cloud.h"
#include "snell/sampling/warp.h"
#include "snell/shading/material.h"
#include "snell/shading/noise.h"
#include "test_util.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

class Pbrt : public test::FileTest {
  protected:
    YAML::Node yaml(const std::string& text) {
        return YAML::Load(pbrt_scene(write("s.pbrt", text)).yaml);
    }
    std::string error(const std::string& text) { return load_error_of("bad.pbrt", text); }
};

// A glowing ball at +x and a dark one at -x, seen from -z looking at the origin with +y
// up: pbrt draws +x on the right (its LookAt's right is up x dir).
std::string two_balls(const std::string& before_lookat) {
    return R"(# comment
Film "rgb" "integer xresolution" [32] "integer yresolution" [16]
Sampler "independent" "integer pixelsamples" 4
)" + before_lookat +
           R"(
LookAt 0 0 -5  0 0 0  0 1 0
Camera "perspective" "float fov" [30]
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [4 4 4]
  Translate 1.2 0 0
  Shape "sphere" "float radius" 0.8
AttributeEnd
Material "diffuse" "rgb reflectance" [0.1 0.1 0.1]
Shape "sphere" "float radius" 0.8 "float zmin" -0.5
)";
}

double half_mean(const Image& img, bool right) {
    double s = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width / 2; ++x)
            s += img.at(right ? img.width - 1 - x : x, y).g;
    return s;
}

TEST_F(Pbrt, PlusXIsOnTheRightAsInPbrt) {
    auto scene = load_scene_file(write("balls.pbrt", two_balls("")));
    Image img = test::render_scene(*scene);
    EXPECT_GT(half_mean(img, true), 10 * half_mean(img, false));
    // Scale -1 1 1 before the camera mirrors pbrt's own view: +x on the left.
    auto mirrored = load_scene_file(write("mirrored.pbrt", two_balls("Scale -1 1 1")));
    Image m = test::render_scene(*mirrored);
    EXPECT_GT(half_mean(m, false), 10 * half_mean(m, true));
    // The partial sphere is cut (pbrt's z is snell's y), with no warning.
    for (const std::string& w : scene->warnings) EXPECT_EQ(w.find("sphere"), w.npos) << w;
    YAML::Node y = yaml(two_balls(""));
    EXPECT_NEAR(y["objects"][1]["y_min"].as<double>(), -0.5, 1e-12);
    EXPECT_FALSE(y["objects"][1]["y_max"]);
}

// Partial quadrics as pbrt-v4 cuts them: a sphere's zmin/zmax/phimax, a disk's
// innerradius/phimax, a cylinder's phimax, all about pbrt's z axis.
TEST_F(Pbrt, PartialQuadricsAreCutAsInPbrt) {
    auto scene = load_scene_file(write("cut.pbrt", R"(WorldBegin
Shape "sphere" "float radius" 1 "float zmin" -0.5 "float zmax" 0.8 "float phimax" 90
Translate 0 0 3
Shape "disk" "float radius" 1 "float innerradius" 0.5 "float phimax" 180
Translate 0 0 3
Shape "cylinder" "float radius" 1 "float zmin" 0 "float zmax" 1 "float phimax" 270
)"));
    EXPECT_TRUE(scene->warnings.empty());
    ASSERT_TRUE(scene->prepare());
    auto hits_at = [&](const Point3& o, const Vector3& d) {
        ShapeHit h;
        return scene->intersect(Ray(o, d), 0, kInfinity, &h) ? h.t : -1.0;
    };
    // With no camera, pbrt's world is mirrored in x (snell's x = -pbrt's x), since
    // pbrt's camera space is left-handed; the points below are in snell's world.
    // The sphere keeps pbrt's phi in [0, 90] degrees (+x toward +y) and z in [-0.5, 0.8].
    const double s2 = std::sqrt(0.5), s3 = std::sqrt(0.75);
    EXPECT_NEAR(hits_at({0, 0, 0}, {-s2, s2, 0}), 1, 1e-9);  // phi 45
    EXPECT_LT(hits_at({-5, 5, 0.9}, {s2, -s2, 0}), 0);       // above zmax
    // Along pbrt's +x at y = 0.5: the crossing at phi 150 is cut, the one at 30 kept.
    EXPECT_NEAR(hits_at({5, 0.5, 0}, {-1, 0, 0}), 5 + s3, 1e-9);
    // The disk at z = 3: the hole (r < 0.5) and phi > 180 (y < 0) are cut away.
    EXPECT_NEAR(hits_at({0, 0.7, 5}, {0, 0, -1}), 2, 1e-9);
    EXPECT_LT(hits_at({0.1, 0.1, 5}, {0, 0, -1}), 0);
    EXPECT_LT(hits_at({0, -0.7, 5}, {0, 0, -1}), 0);
    // The cylinder at z from 6 to 7: phi in (270, 360) (pbrt's x > 0, y < 0) is open.
    EXPECT_NEAR(hits_at({5, 0, 6.5}, {-1, 0, 0}), 4, 1e-9);          // phi 180: kept
    EXPECT_NEAR(hits_at({-0.5, -5, 6.5}, {0, 1, 0}), 5 + s3, 1e-9);  // phi 300 cut
}

// Integrator parameters snell has too: path regularization, and SPPM's initial radius
// (pbrt-v4's default 1) and photons per iteration.
TEST_F(Pbrt, RegularizeAndSppmSettingsMap) {
    YAML::Node y = yaml(
        "Integrator \"volpath\" \"bool regularize\" true\nWorldBegin\n"
        "Shape \"sphere\"\n");
    EXPECT_TRUE(y["render"]["regularize"].as<bool>());
    YAML::Node s = yaml(
        "Integrator \"sppm\" \"integer photonsperiteration\" 5000\n"
        "WorldBegin\nShape \"sphere\"\n");
    EXPECT_EQ(s["render"]["integrator"].as<std::string>(), "sppm");
    EXPECT_EQ(s["render"]["photons"].as<int>(), 5000);
    EXPECT_NEAR(s["render"]["photon_radius"].as<double>(), 1, 1e-12);
    YAML::Node r = yaml(
        "Integrator \"sppm\" \"float radius\" 0.05\nWorldBegin\n"
        "Shape \"sphere\"\n");
    EXPECT_NEAR(r["render"]["photon_radius"].as<double>(), 0.05, 1e-12);
    EXPECT_FALSE(r["render"]["photons"]);
}

// A spectrum named by a file of wavelength-value pairs (pbrt-v4-scenes' killeroos give
// their gold as "spds/Au.eta.spd" and "spds/Au.k.spd"): read as if written inline, so a
// conductor made of them is that metal, not the default copper.
TEST_F(Pbrt, SpectrumFilesAreReadAsTheirPairs) {
    fs::create_directories(dir_ / "spds");
    std::ofstream((dir_ / "spds/eta.spd").string())
        << "# eta of a made-up metal\n400 0.2\n550 0.4  # green\n700 1.6\n";
    std::ofstream((dir_ / "spds/k.spd").string()) << "400 2.0 550 2.5 700 3.5\n";
    std::ofstream((dir_ / "spds/bad.spd").string()) << "400 1 550\n";
    PbrtSceneText out = pbrt_scene(write("spd.pbrt", R"(WorldBegin
Material "conductor" "spectrum eta" "spds/eta.spd" "spectrum k" "spds/k.spd"
Shape "sphere"
Material "conductor" "spectrum eta" [400 0.2 550 0.4 700 1.6] "spectrum k" [400 2.0 550 2.5 700 3.5]
Shape "sphere"
)"));
    EXPECT_TRUE(out.warnings.empty()) << out.warnings[0];
    YAML::Node y = YAML::Load(out.yaml);
    YAML::Node file = y["objects"][0]["material"], inline_ = y["objects"][1]["material"];
    ASSERT_TRUE(file["eta"].IsSequence());
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(file["eta"][c].as<double>(), inline_["eta"][c].as<double>());
        EXPECT_EQ(file["k"][c].as<double>(), inline_["k"][c].as<double>());
    }
    EXPECT_NE(
        error("WorldBegin\nMaterial \"conductor\" \"spectrum eta\" \"spds/bad.spd\"\n"
              "Shape \"sphere\"\n")
            .find("expected wavelength-value pairs, found 3 numbers"),
        std::string::npos);
}

TEST_F(Pbrt, CameraFilmSamplerAndIntegratorMap) {
    YAML::Node y = yaml(R"(
Film "rgb" "integer xresolution" 200 "integer yresolution" 100 "string filename" "x.exr"
  "float whitebalance" 5500
Sampler "zsobol" "integer pixelsamples" 64
Integrator "bdpt" "integer maxdepth" [7]
PixelFilter "gaussian"
LookAt 1 2 3  0 0 0  0 0 1
Camera "perspective" "float fov" 30 "float lensradius" 0.1 "float focaldistance" 4
WorldBegin
Shape "sphere"
)");
    EXPECT_EQ(y["image"]["width"].as<int>(), 200);
    EXPECT_EQ(y["image"]["height"].as<int>(), 100);
    EXPECT_EQ(y["render"]["integrator"].as<std::string>(), "bdpt");
    EXPECT_EQ(y["render"]["max_depth"].as<int>(), 6);  // pbrt counts the first bounce
    EXPECT_EQ(y["render"]["samples"].as<int>(), 64);
    EXPECT_EQ(y["render"]["sampler"].as<std::string>(), "sobol");
    EXPECT_EQ(y["render"]["filter"].as<std::string>(), "gaussian");
    EXPECT_EQ(y["render"]["white_balance"].as<double>(), 5500);
    // fov spans the shorter side (the height here): snell's horizontal fov is wider.
    double want = 2 * std::atan(std::tan(15 * M_PI / 180) * 2) * 180 / M_PI;
    EXPECT_NEAR(y["camera"]["fov"].as<double>(), want, 1e-9);
    EXPECT_NEAR(y["camera"]["aperture"].as<double>(), 0.2, 1e-12);
    EXPECT_NEAR(y["camera"]["focus_distance"].as<double>(), 4, 1e-12);
    // The eye, mirrored through x = 0, and up (0, 0, 1).
    EXPECT_NEAR(y["camera"]["position"][0].as<double>(), -1, 1e-12);
    EXPECT_NEAR(y["camera"]["position"][1].as<double>(), 2, 1e-12);
    EXPECT_NEAR(y["camera"]["position"][2].as<double>(), 3, 1e-12);
    // pbrt's up is z made orthogonal to the view direction: (-3, -6, 5) / sqrt(70),
    // mirrored.
    EXPECT_NEAR(y["camera"]["up"][0].as<double>(), 3 / std::sqrt(70.0), 1e-12);
    EXPECT_NEAR(y["camera"]["up"][2].as<double>(), 5 / std::sqrt(70.0), 1e-12);
}

TEST_F(Pbrt, MaterialsMapOntoSnells) {
    YAML::Node y = yaml(R"(
WorldBegin
MakeNamedMaterial "gold" "string type" "conductor"
    "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k" "float roughness" 0.04
MakeNamedMaterial "glass" "string type" "dielectric" "spectrum eta" "glass-BK7"
MakeNamedMaterial "flint" "string type" "dielectric" "spectrum eta" "glass-LASF9"
MakeNamedMaterial "tab" "string type" "dielectric" "spectrum eta" [400 1.6 500 1.55 700 1.5]
MakeNamedMaterial "coat" "string type" "coateddiffuse" "rgb reflectance" [0.2 0.3 0.4]
    "float roughness" 0 "float eta" 1.4
MakeNamedMaterial "half" "string type" "mix" "string materials" ["gold" "coat"]
    "float amount" 0.25
MakeNamedMaterial "pane" "string type" "thindielectric" "float eta" 1.33
MakeNamedMaterial "lacquer" "string type" "coatedconductor" "float interface.roughness" 0.09
    "rgb reflectance" [0.9 0.6 0.3] "float conductor.roughness" 0.16 "float thickness" 0.02
MakeNamedMaterial "mirror" "string type" "conductor" "rgb reflectance" [0.5 0.5 0.5]
Texture "check" "spectrum" "checkerboard" "rgb tex1" [1 0 0] "rgb tex2" [0 0 1]
    "float uscale" 4 "float vscale" 4
Texture "wood" "spectrum" "imagemap" "string filename" "wood.png" "float uscale" 4
    "float vdelta" 0.5 "float scale" 0.8 "bool invert" true "string encoding" "linear"
Texture "photo" "spectrum" "imagemap" "string filename" "photo.jpg" "string encoding" "linear"
Texture "half" "spectrum" "scale" "texture tex" "wood" "float scale" 0.5
Texture "blend" "spectrum" "mix" "texture tex1" "wood" "rgb tex2" [0 0 1] "float amount" 0.3
MakeNamedMaterial "floor" "string type" "diffuse" "texture reflectance" "wood"
MakeNamedMaterial "dim" "string type" "diffuse" "texture reflectance" "half"
MakeNamedMaterial "blended" "string type" "diffuse" "texture reflectance" "blend"
MakeNamedMaterial "print" "string type" "diffuse" "texture reflectance" "photo"
Material "diffuse" "texture reflectance" "check"
Shape "sphere"
)");
    YAML::Node m = y["materials"];
    YAML::Node wood = m["floor"]["reflectance"];
    EXPECT_EQ(wood["type"].as<std::string>(), "image");
    EXPECT_EQ(wood["encoding"].as<std::string>(), "linear");
    EXPECT_EQ(wood["uv_scale"][0].as<double>(), 4);
    EXPECT_EQ(wood["uv_scale"][1].as<double>(), 1);
    EXPECT_EQ(wood["uv_offset"][1].as<double>(), 0.5);
    EXPECT_EQ(wood["scale"].as<double>(), 0.8);
    EXPECT_TRUE(wood["invert"].as<bool>());
    EXPECT_EQ(m["dim"]["reflectance"]["type"].as<std::string>(), "product");
    EXPECT_EQ(m["dim"]["reflectance"]["b"].as<double>(), 0.5);
    EXPECT_EQ(m["blended"]["reflectance"]["type"].as<std::string>(), "mix");
    EXPECT_EQ(m["blended"]["reflectance"]["amount"].as<double>(), 0.3);
    // pbrt-v4 decodes a JPEG as sRGB whatever its "encoding" says.
    EXPECT_EQ(m["print"]["reflectance"]["encoding"].as<std::string>(), "srgb");
    EXPECT_EQ(m["gold"]["type"].as<std::string>(), "conductor");
    EXPECT_EQ(m["gold"]["metal"].as<std::string>(), "Au");
    EXPECT_NEAR(m["gold"]["roughness"].as<double>(), 0.2, 1e-12);  // remapped: sqrt
    EXPECT_EQ(m["glass"]["ior"].as<std::string>(), "BK7");
    EXPECT_EQ(m["flint"]["ior"].as<std::string>(), "LASF9");
    EXPECT_EQ(m["tab"]["ior"]["table"].size(), 6u);
    EXPECT_EQ(m["tab"]["ior"]["table"][3].as<double>(), 1.55);
    EXPECT_EQ(m["coat"]["type"].as<std::string>(), "coated_diffuse");
    EXPECT_NEAR(m["coat"]["ior"].as<double>(), 1.4, 1e-12);
    EXPECT_TRUE(m["coat"]["pbrt_weights"].as<bool>());
    EXPECT_EQ(m["coat"]["max_depth"].as<int>(), 10);
    EXPECT_EQ(m["lacquer"]["type"].as<std::string>(), "coated_conductor");
    EXPECT_NEAR(m["lacquer"]["coat_roughness"].as<double>(), 0.3, 1e-12);
    EXPECT_NEAR(m["lacquer"]["roughness"].as<double>(), 0.4, 1e-12);
    EXPECT_NEAR(m["lacquer"]["thickness"].as<double>(), 0.02, 1e-12);
    EXPECT_NEAR(m["lacquer"]["reflectance"][1].as<double>(), 0.6, 1e-12);
    // A conductor of reflectance r: snell's conductor reflectance, the index 1 + i 2
    // sqrt(r) / sqrt(1 - r) (at each wavelength), which reflects r at normal incidence.
    EXPECT_NEAR(m["mirror"]["reflectance"][0].as<double>(), 0.5, 1e-12);
    auto metal = test::scene_from(
        "version: 1\ncamera: {position: [0,0,1], look_at: [0,0,0]}\n"
        "objects: [{type: sphere, material: {type: conductor, reflectance: [0.5, 0.2, "
        "0.8], roughness: 0.1}}]\n");
    IsectPoint at;
    at.normal = at.geometric_normal = Normal3(0, 0, 1);
    Color f0 =
        make_bsdf(*metal->shapes().at(0)->material, at, MaterialContext{}).albedo();
    EXPECT_NEAR(f0.r, 0.5, 1e-12);
    EXPECT_NEAR(f0.g, 0.2, 1e-12);
    EXPECT_NEAR(f0.b, 0.8, 1e-12);
    EXPECT_EQ(m["half"]["type"].as<std::string>(), "mix");
    EXPECT_EQ(m["half"]["materials"][1].as<std::string>(), "coat");
    EXPECT_NEAR(m["half"]["amount"].as<double>(), 0.25, 1e-12);
    EXPECT_TRUE(m["pane"]["thin"].as<bool>());
    YAML::Node obj = y["objects"][0];
    EXPECT_EQ(obj["material"]["reflectance"]["type"].as<std::string>(), "checker");
    EXPECT_EQ(obj["material"]["reflectance"]["space"].as<std::string>(), "uv");
    EXPECT_EQ(obj["material"]["reflectance"]["uv_scale"][1].as<double>(), 4);
    // And it builds: every material is one snell reads (with images to read).
    Image texel(1, 1);
    write_image(texel, (dir_ / "wood.png").string());
    fs::copy_file(dir_ / "wood.png", dir_ / "photo.png");
    {
        std::ifstream in((dir_ / "s.pbrt").string());
        std::string text((std::istreambuf_iterator<char>(in)),
                         std::istreambuf_iterator<char>());
        text.replace(text.find("photo.jpg"), 9, "photo.png");
        std::ofstream((dir_ / "s.pbrt").string()) << text;
    }
    auto scene = load_scene_file((dir_ / "s.pbrt").string());
    EXPECT_GE(scene->materials.size(), 13u);
}

// A material's "normalmap" (tangent-space normals in the frame of dp/du and the
// normal, read as linear values) and "displacement" (a float texture, bump-mapped) bend
// the shading normal as pbrt-v4's NormalMap and BumpMap do.
TEST_F(Pbrt, NormalMapsAndDisplacementBendTheShadingNormal) {
    Image tilt(1, 1);
    tilt.at(0, 0) = Color(0.8, 0.5, 0.9);  // the tangent-space normal (0.6, 0, 0.8)
    write_image(tilt, (dir_ / "tilt.exr").string());
    std::string quad =
        R"(Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  1 1 0  0 1 0]
    "point2 uv" [0 0  1 0  1 1  0 1] "integer indices" [0 1 2  0 2 3]
)";
    std::string text =
        "WorldBegin\n"
        "Texture \"h\" \"float\" \"imagemap\" \"string filename\" \"tilt.exr\"\n"
        "Material \"diffuse\" \"string normalmap\" \"tilt.exr\"\n" +
        quad +
        "Material \"conductor\" \"texture displacement\" \"h\"\n"
        "    \"string normalmap\" \"tilt.exr\"\n" +
        quad;
    PbrtSceneText out = pbrt_scene(write("bent.pbrt", text));
    YAML::Node y = YAML::Load(out.yaml);
    EXPECT_EQ(y["objects"][0]["material"]["normal_map"].as<std::string>(), "tilt.exr");
    // With both, the displacement wins (a warning says the normal map is ignored).
    EXPECT_EQ(y["objects"][1]["material"]["bump"]["type"].as<std::string>(), "image");
    EXPECT_FALSE(y["objects"][1]["material"]["normal_map"]);
    bool warned = false;
    for (const std::string& w : out.warnings)
        warned = warned || w.find("ignores its 'normalmap'") != std::string::npos;
    EXPECT_TRUE(warned);

    auto scene = load_scene_file((dir_ / "bent.pbrt").string());
    ASSERT_TRUE(scene->prepare());
    Ray r(Point3(-0.3, 0.6, 2), Vector3(0, 0, -1));
    ShapeHit h;
    ASSERT_TRUE(scene->intersect(r, 0, kInfinity, &h));
    IsectPoint at;
    scene->fill(r, h, &at);
    Bsdf b = make_bsdf(*at.material, at, {});
    // (0.6, 0, 0.8) in the frame x = dp/du (made normal to n), z = n.
    Vector3 n(at.normal), x = at.dpdu - n * dot(at.dpdu, n);
    Vector3 expect = normalize(normalize(x) * 0.6 + n * 0.8);
    EXPECT_NEAR(dot(b.frame().z, expect), 1, 1e-9);
}

// pbrt-v4's noise textures (fbm, wrinkled, windy) in the frame of their Texture
// directive's transform, as bump maps or anywhere a float texture goes.
// directionmix: tex1 where the normal is along dir (in the Texture directive's frame).
TEST_F(Pbrt, DirectionMixTexturesMap) {
    YAML::Node y = yaml(R"(WorldBegin
AttributeBegin
  Rotate 90 1 0 0
  Texture "moss" "spectrum" "directionmix" "rgb tex1" [0 1 0] "rgb tex2" [0.5 0.5 0.5]
      "vector3 dir" [0 1 0]
AttributeEnd
Material "diffuse" "texture reflectance" "moss"
Shape "sphere"
)");
    YAML::Node t = y["objects"][0]["material"]["reflectance"];
    EXPECT_EQ(t["type"].as<std::string>(), "direction_mix");
    // +y turned 90 degrees about x is +z (snell's world mirrors x, which leaves z).
    EXPECT_NEAR(t["direction"][2].as<double>(), 1, 1e-12);
    EXPECT_NEAR(t["a"][1].as<double>(), 1, 1e-12);
    auto scene = load_scene_file(write("moss.pbrt", R"(WorldBegin
Texture "moss" "spectrum" "directionmix" "rgb tex1" [0 1 0] "rgb tex2" [0.5 0.5 0.5]
Material "diffuse" "texture reflectance" "moss"
Shape "sphere"
)"));
    EXPECT_TRUE(scene->warnings.empty());
}

TEST_F(Pbrt, NoiseTexturesMapOntoSnellsNoise) {
    std::string text = R"(WorldBegin
AttributeBegin
  Scale 2 2 2
  Texture "waves" "float" "windy"
  Texture "rough" "float" "fbm" "integer octaves" 4 "float roughness" 0.3
  Texture "crinkle" "float" "wrinkled"
AttributeEnd
Material "dielectric" "texture displacement" "waves"
Shape "sphere"
Material "conductor" "texture roughness" "rough"
Shape "sphere" "float radius" 0.5
Material "diffuse" "texture reflectance" "crinkle"
Translate 5 0 0
Shape "sphere" "float radius" 0.25
)";
    YAML::Node y = yaml(text);
    YAML::Node waves = y["objects"][0]["material"]["bump"];
    EXPECT_EQ(waves["type"].as<std::string>(), "noise");
    EXPECT_EQ(waves["noise"].as<std::string>(), "windy");
    EXPECT_FALSE(waves["octaves"]);
    YAML::Node rough = y["objects"][1]["material"]["roughness"];
    EXPECT_EQ(rough["noise"].as<std::string>(), "fbm");
    EXPECT_EQ(rough["octaves"].as<int>(), 4);
    EXPECT_NEAR(rough["roughness"].as<double>(), 0.3, 1e-12);
    YAML::Node crinkle = y["objects"][2]["material"]["reflectance"];
    EXPECT_EQ(crinkle["noise"].as<std::string>(), "wrinkled");
    EXPECT_EQ(crinkle["octaves"].as<int>(), 8);  // pbrt-v4's defaults
    EXPECT_NEAR(crinkle["roughness"].as<double>(), 0.5, 1e-12);
    // Placed by the directive's transform: at a world point p the texture reads p / 2
    // (pbrt's x mirrored into snell's world, as everywhere without a camera).
    auto scene = load_scene_file(write("noise.pbrt", text));
    ASSERT_TRUE(scene->prepare());
    Ray r(Point3(-4.95, 0.1, 3), Vector3(0, 0, -1));  // the third sphere, at pbrt's x = 5
    ShapeHit h;
    ASSERT_TRUE(scene->intersect(r, 0, kInfinity, &h));
    IsectPoint at;
    scene->fill(r, h, &at);
    Point3 q = at.point;
    EXPECT_NEAR(make_bsdf(*at.material, at, {}).diffuse_albedo().r,
                turbulence({-q.x / 2, q.y / 2, q.z / 2}, 0.5, 8), 1e-9);
}

// The Film's cropwindow (fractions; pbrt-v4's ceil(size * fraction) pixels) and
// pixelbounds: the image rendered is that part of the full one.
TEST_F(Pbrt, CropWindowsAndPixelBoundsCropTheImage) {
    auto scene = load_scene_file(write("crop.pbrt", R"(Film "rgb" "integer xresolution" 40
    "integer yresolution" 30 "float cropwindow" [0.8 0.25 0.1 0.9]
WorldBegin
Shape "sphere"
)"));
    EXPECT_EQ(scene->options.width, 32 - 10);
    EXPECT_EQ(scene->options.height, 27 - 3);
    EXPECT_EQ(scene->options.crop.x0, 10);
    EXPECT_EQ(scene->options.crop.full_height, 30);
    auto bounds =
        load_scene_file(write("bounds.pbrt", R"(Film "rgb" "integer xresolution" 40
    "integer yresolution" 30 "integer pixelbounds" [5 25 0 50]
WorldBegin
Shape "sphere"
)"));
    EXPECT_EQ(bounds->options.width, 20);
    EXPECT_EQ(bounds->options.height, 30);  // clamped to the image, as pbrt-v4 does
    EXPECT_EQ(bounds->options.crop.x0, 5);
    EXPECT_NE(
        error("Film \"rgb\" \"float cropwindow\" [0.5 0.5 0 1]\nWorldBegin\n"
              "Shape \"sphere\"\n")
            .find("bad.pbrt:1:6: error: image.crop: the crop window holds no pixel"),
        std::string::npos);
}

// pbrt-v4's shape "alpha" (a float or a float texture) becomes the mesh's material's
// cut-out (stochastic, as pbrt-v4 tests it), and an analytic shape's too.
TEST_F(Pbrt, AlphaCutsShapesOut) {
    PbrtSceneText out = pbrt_scene(write("alpha.pbrt", R"(WorldBegin
MakeNamedMaterial "red" "string type" "diffuse" "rgb reflectance" [0.8 0.1 0.1]
NamedMaterial "red"
Texture "holes" "float" "checkerboard" "float tex1" 1 "float tex2" 0
Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0] "integer indices" [0 1 2]
    "float alpha" 0.25
Shape "trianglemesh" "point3 P" [0 0 1  1 0 1  0 1 1] "integer indices" [0 1 2]
    "texture alpha" "holes"
Shape "sphere" "float alpha" 0.5
)"));
    YAML::Node y = YAML::Load(out.yaml);
    YAML::Node objs = y["objects"];
    ASSERT_EQ(objs.size(), 3u);
    EXPECT_NEAR(objs[0]["material"]["alpha"].as<double>(), 0.25, 1e-12);
    EXPECT_NEAR(objs[0]["material"]["reflectance"][0].as<double>(), 0.8, 1e-12);
    EXPECT_TRUE(objs[1]["material"]["alpha"].IsMap());
    // The sphere too: the named material's copy with the cut-out, and no warning.
    EXPECT_NEAR(objs[2]["material"]["alpha"].as<double>(), 0.5, 1e-12);
    EXPECT_NEAR(objs[2]["material"]["reflectance"][0].as<double>(), 0.8, 1e-12);
    EXPECT_TRUE(out.warnings.empty());
    // It renders: the loader accepts the cut-out materials.
    EXPECT_NO_THROW(load_scene_file((dir_ / "alpha.pbrt").string()));
}

// Attribute: shared parameters that later directives of its target take unless they
// give their own, scoped by AttributeBegin/End like the rest of the graphics state.
TEST_F(Pbrt, AttributesAreSharedParameters) {
    YAML::Node y = yaml(R"(WorldBegin
AttributeBegin
  Attribute "shape" "float radius" 0.25
  Attribute "light" "rgb I" [1 2 3]
  Shape "sphere"
  Shape "sphere" "float radius" 2
  LightSource "point"
  Attribute "shape" "float radius" 0.5
  Shape "sphere"
AttributeEnd
Shape "sphere"
)");
    YAML::Node o = y["objects"];
    ASSERT_EQ(o.size(), 4u);
    EXPECT_EQ(o[0]["radius"].as<double>(), 0.25);
    EXPECT_EQ(o[1]["radius"].as<double>(), 2);
    EXPECT_EQ(o[2]["radius"].as<double>(), 0.5);  // replaced by the later Attribute
    EXPECT_EQ(o[3]["radius"].as<double>(), 1);    // out of the block: pbrt's default
    ASSERT_EQ(y["lights"].size(), 1u);
    EXPECT_GT(y["lights"][0]["color"][2].as<double>(),
              y["lights"][0]["color"][0].as<double>());
    EXPECT_NE(error("WorldBegin\nAttribute \"camera\" \"float fov\" 30\n")
                  .find("Attribute: unknown target 'camera'"),
              std::string::npos);
}

// loopsubdiv is snell's Loop subdivision of the control mesh, pbrt-v4's 3 levels by
// default: a tetrahedron becomes 4 * 4^3 triangles on its limit surface.
TEST_F(Pbrt, LoopSubdivisionSurfacesAreSubdivided) {
    std::string text = R"(WorldBegin
Shape "loopsubdiv" "point3 P" [0 0 0  1 0 0  0 1 0  0 0 1]
    "integer indices" [0 2 1  0 1 3  0 3 2  1 2 3]
Shape "loopsubdiv" "integer levels" 1 "point3 P" [0 0 0  1 0 0  0 1 0  0 0 1]
    "integer indices" [0 2 1  0 1 3  0 3 2  1 2 3]
)";
    YAML::Node y = yaml(text);
    EXPECT_EQ(y["objects"][0]["subdivide"].as<int>(), 3);
    EXPECT_EQ(y["objects"][1]["subdivide"].as<int>(), 1);
    auto scene = load_scene_file(write("loop.pbrt", text));
    uint64_t tris = 0;
    for (const Shape* s : scene->shapes()) tris += s->triangle_count();
    EXPECT_EQ(tris, 4u * 64 + 4u * 4);
    EXPECT_NE(
        error("WorldBegin\nShape \"loopsubdiv\" \"integer levels\" 2.5 \"point3 P\" "
              "[0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2]\n")
            .find("whole number"),
        std::string::npos);
}

// pbrt-v4's texture mappings become snell's projected textures in the frame of the
// Texture directive's CTM (mirrored as the world is), planar with its v1, v2 and
// deltas; "black" and "clamp" wraps are kept; an unknown mapping is an error.
TEST_F(Pbrt, TextureMappingsAndWrapsMap) {
    YAML::Node y = yaml(R"(WorldBegin
AttributeBegin
  Translate 0 0 5
  Texture "p" "spectrum" "checkerboard" "string mapping" "planar" "vector3 v1" [0 0 1]
      "float udelta" 0.5 "rgb tex1" [1 1 1] "rgb tex2" [0 0 0]
AttributeEnd
Texture "s" "spectrum" "imagemap" "string filename" "t.png" "string mapping" "spherical"
    "string wrap" "black" "float uscale" 3
Material "diffuse" "texture reflectance" "p"
Shape "sphere"
Material "diffuse" "texture reflectance" "s"
Shape "sphere"
)");
    YAML::Node p = y["objects"][0]["material"]["reflectance"];
    EXPECT_EQ(p["type"].as<std::string>(), "projected");
    EXPECT_EQ(p["projection"].as<std::string>(), "planar");
    EXPECT_EQ(p["v1"][2].as<double>(), 1);
    EXPECT_EQ(p["offset"][0].as<double>(), 0.5);
    EXPECT_EQ(p["transform"][0]["matrix"][11].as<double>(), 5);  // the Translate
    EXPECT_EQ(p["texture"]["type"].as<std::string>(), "checker");
    EXPECT_FALSE(p["texture"]["uv_offset"].IsDefined());  // planar takes the deltas
    YAML::Node s = y["objects"][1]["material"]["reflectance"];
    EXPECT_EQ(s["projection"].as<std::string>(), "spherical");
    EXPECT_EQ(s["texture"]["wrap"].as<std::string>(), "black");
    EXPECT_FALSE(s["texture"]["uv_scale"].IsDefined());  // uscale is the uv mapping's
    EXPECT_NE(error("WorldBegin\nTexture \"x\" \"float\" \"checkerboard\" \"string "
                    "mapping\" \"cubic\"\n")
                  .find("unknown texture mapping 'cubic'"),
              std::string::npos);
}

// A sphere's (u, v) are pbrt-v4's: about its z axis, phi from +x toward +y, v from the
// -z pole (0) to the +z pole (1). snell's world is pbrt's mirrored in x.
TEST_F(Pbrt, SpheresKeepPbrtsParameterization) {
    auto scene = load_scene_file(write("ball.pbrt", "WorldBegin\nShape \"sphere\"\n"));
    ASSERT_TRUE(scene->prepare());
    auto uv_at = [&](const Point3& pbrt_point) {
        Point3 p(-pbrt_point.x, pbrt_point.y, pbrt_point.z);  // the mirror
        Vector3 out(p.x, p.y, p.z);
        Ray r(p + out * 4, -out);
        ShapeHit h;
        EXPECT_TRUE(scene->intersect(r, 0, kInfinity, &h));
        IsectPoint i;
        scene->fill(r, h, &i);
        return i.uv;
    };
    Point2 top = uv_at({0, 0.6, 0.8}), side = uv_at({0, 1, 0}), front = uv_at({1, 0, 0});
    EXPECT_NEAR(top.y, 1 - std::acos(0.8) / kPi, 1e-9);
    EXPECT_NEAR(top.x, 0.25, 1e-9);
    EXPECT_NEAR(side.x, 0.25, 1e-9);
    EXPECT_NEAR(side.y, 0.5, 1e-9);
    EXPECT_NEAR(front.x, 0, 1e-9);
}

TEST_F(Pbrt, LightsShapesInstancesAndIncludes) {
    write("inc.pbrt", R"(
ObjectBegin "tri"
  Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 1 0] "integer indices" [0 1 2]
      "point2 uv" [0 0 1 0 0 1]
ObjectEnd
)");
    YAML::Node y = yaml(R"(
WorldBegin
LightSource "point" "point3 from" [1 2 3] "blackbody I" [3000] "float scale" 5
LightSource "spot" "point3 from" [0 5 0] "point3 to" [0 0 0] "float coneangle" 20
    "float conedeltaangle" 4 "rgb I" [1 0.5 0.25]
LightSource "distant" "point3 from" [0 0 0] "point3 to" [0 -1 0] "spectrum L" "stdillum-D65"
LightSource "infinite" "rgb L" [0.1 0.2 0.3]
Include "inc.pbrt"
ObjectInstance "tri"
Translate 0 0 2
ObjectInstance "tri"
Shape "disk" "float radius" 2 "float height" 0.5
Shape "cylinder" "float radius" 1 "float zmin" -1 "float zmax" 2
Shape "bilinearmesh" "point3 P" [0 0 0 1 0 0 0 1 0 1 1 0]
)");
    YAML::Node l = y["lights"];
    ASSERT_EQ(l.size(), 4u);
    EXPECT_EQ(l[0]["type"].as<std::string>(), "point");
    EXPECT_NEAR(l[0]["position"][0].as<double>(), -1, 1e-12);  // mirrored
    EXPECT_EQ(l[0]["spectrum"].as<std::string>().rfind("blackbody 3000", 0), 0u);
    EXPECT_NEAR(l[0]["intensity"].as<double>(), 5, 1e-12);
    EXPECT_EQ(l[1]["type"].as<std::string>(), "spot");
    EXPECT_NEAR(l[1]["angle"].as<double>(), 20, 1e-12);
    EXPECT_NEAR(l[1]["inner_angle"].as<double>(), 16, 1e-12);
    EXPECT_EQ(l[2]["type"].as<std::string>(), "directional");
    EXPECT_NEAR(l[2]["direction"][1].as<double>(), -1, 1e-12);
    EXPECT_EQ(l[2]["spectrum"].as<std::string>(), "D65");
    EXPECT_EQ(l[3]["type"].as<std::string>(), "environment");
    EXPECT_EQ(y["definitions"]["tri"]["type"].as<std::string>(), "group");
    YAML::Node o = y["objects"];
    ASSERT_EQ(o.size(), 5u);
    EXPECT_EQ(o[0]["type"].as<std::string>(), "instance");
    EXPECT_EQ(o[1]["type"].as<std::string>(), "instance");
    EXPECT_EQ(o[2]["type"].as<std::string>(), "disk");
    EXPECT_EQ(o[3]["type"].as<std::string>(), "cylinder");
    EXPECT_NEAR(o[3]["height"].as<double>(), 3, 1e-12);
    EXPECT_EQ(o[4]["indices"].size(), 2u);  // the quad as two triangles
    auto scene = load_scene_file((dir_ / "s.pbrt").string());
    EXPECT_EQ(scene->lights.size(), 4u);
}

// A mirroring transform keeps a mesh's outward side: a one-sided emitting triangle
// facing the camera, placed by Scale -1 1 1, still lights the image.
TEST_F(Pbrt, MirroredMeshesKeepTheirOutwardSide) {
    std::string s = R"(
Film "rgb" "integer xresolution" 8 "integer yresolution" 8
Sampler "independent" "integer pixelsamples" 1
LookAt 0 0 -3  0 0 0  0 1 0
Camera "perspective" "float fov" 60
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [1 1 1]
  SCALE
  Shape "trianglemesh" "point3 P" [-2 -2 0  2 -2 0  0 2 0] "integer indices" [0 2 1]
AttributeEnd
)";
    for (const char* scale : {"", "Scale -1 1 1", "Scale 1 -1 1"}) {
        std::string t = s;
        t.replace(t.find("SCALE"), 5, scale);
        auto scene = load_scene_file(write("tri.pbrt", t));
        scene->options.spectral = false;  // exact white at one sample
        Image img = test::render_scene(*scene);
        EXPECT_NEAR(img.at(4, 4).g, 1.0, 1e-9) << scale;
    }
}

// scenes/cornell.pbrt is scenes/cornell.yaml written in pbrt-v4's format (its view
// mirrored by Scale -1 1 1, as pbrt needs for the red wall to be on the left): the two
// render the same image, to rounding (the camera's position comes back through the
// inverse of pbrt's LookAt).
TEST(PbrtFiles, TheCornellBoxRendersAsItsYamlTwin) {
    Image img[2];
    int k = 0;
    for (const char* f : {"/scenes/cornell.yaml", "/scenes/cornell.pbrt"}) {
        auto scene = load_scene_file(test::source_dir() + f);
        EXPECT_EQ(scene->options.spectral, std::string(f).ends_with(".pbrt"));
        scene->options.spectral = true;  // the pbrt file's, as pbrt-v4's
        scene->options.width = scene->options.height = 32;
        scene->options.samples = 4;
        img[k++] = test::render_scene(*scene);
    }
    EXPECT_LT(test::max_difference(img[0], img[1]), 1e-9);
}

// An infinite light's image is pbrt-v4's equal-area square in the light's frame: a map
// bright over its +z hemisphere, turned to +y by the light's transform, is a sky over a
// white floor; its "illuminance" scales it as pbrt-v4 measures a map (the luminance
// times cos over the upper hemisphere, each texel counted as 2 pi / texels, which is
// half the irradiance the map then gives: the floor sees 2 E_v). A uniform sky's
// illuminance is pi L, as in pbrt-v4.
TEST_F(Pbrt, InfiniteLightImagesAreEqualAreaMapsInTheLightsFrame) {
    Image sky(32, 32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x)
            sky.at(x, y) = Color(
                equal_area_square_to_sphere({(x + 0.5) / 32, (y + 0.5) / 32}).z > 0);
    write_image(sky, (dir_ / "sky.exr").string());
    std::string text = R"(Film "rgb" "integer xresolution" 8 "integer yresolution" 8
Sampler "independent" "integer pixelsamples" 256
Integrator "path" "integer maxdepth" 1
LookAt 0 5 0  0 0 0  0 0 1
Camera "perspective" "float fov" 10
WorldBegin
AttributeBegin
  Rotate -90 1 0 0
  LightSource "infinite" "string filename" "sky.exr" "float illuminance" 2
AttributeEnd
Material "diffuse" "rgb reflectance" [0.5 0.5 0.5]
Shape "trianglemesh" "point3 P" [-50 0 -50  50 0 -50  50 0 50  -50 0 50]
  "integer indices" [0 2 1  0 3 2]
)";
    YAML::Node y = yaml(text);
    YAML::Node env = y["lights"][0];
    EXPECT_EQ(env["mapping"].as<std::string>(), "equal_area");
    EXPECT_EQ(env["file"].as<std::string>(), "sky.exr");
    ASSERT_TRUE(env["transform"].IsDefined());
    EXPECT_NEAR(env["intensity"].as<double>(), 4 / kPi, 0.02 * 4 / kPi);
    auto scene = load_scene_file(write("sky.pbrt", text));
    Image img = test::render_scene(*scene);
    Color mean;
    for (const Color& c : img.pixels) mean += c / double(img.pixels.size());
    EXPECT_NEAR(mean.g, 0.5 * 4 / kPi, 0.02) << "the floor under the sky";
    EXPECT_NEAR(mean.r, mean.b, 0.01);
    // pbrt-v4 weighs an EXR's channels in the file's order (B, G, R) by R's, G's and
    // B's luminance weights: a coloured map is scaled as it scales it.
    Image tinted(32, 32);
    for (Color& c : tinted.pixels) c = Color(1, 0.5, 0.25);
    write_image(tinted, (dir_ / "tinted.exr").string());
    YAML::Node t = yaml(R"(WorldBegin
LightSource "infinite" "string filename" "tinted.exr" "float illuminance" 2
Shape "sphere"
)");
    double k = (0.2126 * 0.25 + 0.7152 * 0.5 + 0.0722 * 1) * kPi / 2;
    EXPECT_NEAR(t["lights"][0]["intensity"].as<double>(), 2 / k, 0.02 * 2 / k);
    // Uniform: L = E_v / pi whatever L's colour (pbrt-v4 divides out only its
    // illuminant's luminance).
    YAML::Node u = yaml(R"(WorldBegin
LightSource "infinite" "rgb L" [0.2 0.4 0.6] "float illuminance" 3 "float scale" 2
Shape "sphere"
)");
    EXPECT_NEAR(u["lights"][0]["intensity"].as<double>(), 6 / kPi, 1e-12);
    EXPECT_NE(error(R"(WorldBegin
LightSource "infinite" "string filename" "sky.exr" "rgb L" [1 1 1]
)")
                  .find("both 'L' and 'filename'"),
              std::string::npos);
    EXPECT_NE(error(R"(WorldBegin
LightSource "infinite" "string filename" "nothere.exr" "float illuminance" 1
)")
                  .find("bad.pbrt:2:13: error: infinite: cannot read image"),
              std::string::npos);
}

// A blackbody or CIE illuminant area light keeps its spectrum (snell's
// pbrt-v4's spherical camera, in snell's layout, shows what pbrt-v4 shows where pbrt-v4
// shows it: equirectangular, the camera's +z (ahead) at a quarter of the width and -x
// at the centre; equal-area, each where pbrt-v4's EqualAreaSphereToSquare puts the
// camera-space direction (x, z, y).
TEST_F(Pbrt, SphericalCamerasKeepPbrtsLayout) {
    for (std::string mapping : {"equirectangular", "equalarea"}) {
        SCOPED_TRACE(mapping);
        const int w = 48, h = mapping == "equalarea" ? 48 : 24;
        std::string text =
            "LookAt 0 0 0  0 0 1  0 1 0\nCamera \"spherical\" \"string mapping\" \"" +
            mapping + "\"\nFilm \"rgb\" \"integer xresolution\" " + std::to_string(w) +
            " \"integer yresolution\" " + std::to_string(h) + R"(
Sampler "independent" "integer pixelsamples" 4
Integrator "path" "integer maxdepth" 1
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [0 10 0]
  Translate 0 0 5
  Shape "sphere" "float radius" 0.6
AttributeEnd
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [10 0 0]
  Translate -5 0 0
  Shape "sphere" "float radius" 0.6
AttributeEnd
)";
        auto scene = load_scene_file(write("s.pbrt", text));
        Image img = test::render_scene(*scene);
        // The brightest pixel of a channel, as a fraction of the image.
        auto brightest = [&](int c) {
            Point2 best{-1, -1};
            double top = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    if (img.at(x, y)[c] > top)
                        top = img.at(x, y)[c], best = {(x + 0.5) / w, (y + 0.5) / h};
            return best;
        };
        Point2 ahead = brightest(1), left = brightest(0);
        Point2 want_ahead{0.25, 0.5}, want_left{0.5, 0.5};
        if (mapping == "equalarea") {
            want_ahead = equal_area_sphere_to_square(Vector3(0, 1, 0));  // camera +z
            want_left = equal_area_sphere_to_square(Vector3(-1, 0, 0));  // camera -x
        }
        EXPECT_NEAR(ahead.x, want_ahead.x, 1.5 / w);
        EXPECT_NEAR(ahead.y, want_ahead.y, 1.5 / h);
        EXPECT_NEAR(left.x, want_left.x, 1.5 / w);
        EXPECT_NEAR(left.y, want_left.y, 1.5 / h);
    }
}

// pbrt-v4's realistic camera is snell's: the same lens file, stop, focus distance and
// film diagonal.
TEST_F(Pbrt, RealisticCamerasKeepTheirLens) {
    fs::copy_file(test::source_dir() + "/scenes/lenses/dgauss-50mm.dat",
                  dir_ / "dgauss.dat");
    std::string text = R"(
LookAt 0 0 -5  0 0 0  0 1 0
Camera "realistic" "string lensfile" "dgauss.dat" "float aperturediameter" 6
    "float focusdistance" 5 "string aperture" "pentagon"
Film "rgb" "integer xresolution" 16 "integer yresolution" 12 "float diagonal" 24
WorldBegin
LightSource "infinite" "rgb L" [1 1 1]
Shape "sphere"
)";
    YAML::Node y = YAML::Load(pbrt_scene(write("r.pbrt", text)).yaml);
    YAML::Node c = y["camera"];
    EXPECT_EQ(c["projection"].as<std::string>(), "realistic");
    EXPECT_NE(c["lens"].as<std::string>().find("dgauss.dat"), std::string::npos);
    EXPECT_EQ(c["aperture_diameter"].as<double>(), 6);
    EXPECT_EQ(c["focus_distance"].as<double>(), 5);
    EXPECT_EQ(c["film_diagonal"].as<double>(), 24);
    EXPECT_EQ(c["aperture_shape"].as<std::string>(), "pentagon");
    auto scene = load_scene_file(write("r2.pbrt", text));
    ASSERT_TRUE(scene->camera_desc.lens);
    EXPECT_NEAR(scene->camera_desc.lens->film_diagonal(), 0.024, 1e-12);
    EXPECT_NEAR(scene->camera_desc.lens->focal_length(), 0.05, 0.0015);
    EXPECT_NE(error("Camera \"realistic\"\nWorldBegin\n")
                  .find("expected a \"string lensfile\""),
              std::string::npos);
}

// emission_spectrum); an RGB one is RGB.
TEST_F(Pbrt, AreaLightSpectraStaySpectra) {
    YAML::Node y = yaml(R"(
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "blackbody L" [3000] "float scale" 4
  Shape "sphere"
AttributeEnd
AttributeBegin
  AreaLightSource "diffuse" "spectrum L" "stdillum-F2"
  Shape "disk"
AttributeEnd
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [1 2 3]
  Shape "disk"
AttributeEnd
)");
    YAML::Node o = y["objects"];
    EXPECT_EQ(o[0]["material"]["emission_spectrum"].as<std::string>().rfind(
                  "blackbody 3000", 0),
              0u);
    EXPECT_NEAR(o[0]["material"]["emission"].as<double>(), 4, 1e-12);
    EXPECT_EQ(o[1]["material"]["emission_spectrum"].as<std::string>(), "F2");
    EXPECT_EQ(o[1]["v"].as<std::string>(), "pbrt");  // a disk's v runs from the rim
    EXPECT_FALSE(o[2]["material"]["emission_spectrum"]);
    EXPECT_NEAR(o[2]["material"]["emission"][2].as<double>(), 3, 1e-12);
    auto scene = load_scene_file((dir_ / "s.pbrt").string());
    EXPECT_TRUE(scene->spectral_used);
}

TEST_F(Pbrt, CloudMediaBecomeSnellsBakedClouds) {
    PbrtSceneText out = pbrt_scene(write("c.pbrt", R"(
LookAt 0 0 -5  0 0 0  0 1 0
Camera "perspective"
WorldBegin
AttributeBegin
Translate 1 0 0
Scale 2 1 1
MakeNamedMedium "sky" "string type" "cloud" "float density" 2 "float wispiness" 0.5
    "point3 p0" [0 0 0] "point3 p1" [1 2 1] "rgb sigma_s" [1 2 3]
AttributeEnd
AttributeBegin
Rotate 30 0 1 0
MakeNamedMedium "turned" "string type" "cloud" "float wispiness" 0
AttributeEnd
MediumInterface "sky" ""
Shape "sphere"
)"));
    YAML::Node y = YAML::Load(out.yaml);
    YAML::Node sky = y["media"]["sky"];
    ASSERT_TRUE(sky.IsDefined()) << out.yaml;
    EXPECT_EQ(sky["type"].as<std::string>(), "cloud");
    EXPECT_EQ(sky["density"].as<double>(), 2);
    EXPECT_EQ(sky["wispiness"].as<double>(), 0.5);
    EXPECT_EQ(sky["frequency"].as<double>(), 5);  // pbrt-v4's default
    EXPECT_EQ(sky["max"][1].as<double>(), 2);
    EXPECT_EQ(sky["sigma_s"][2].as<double>(), 3);
    EXPECT_TRUE(sky["transform"].IsDefined());
    // Rotated: the grid turns with it.
    ASSERT_TRUE(y["media"]["turned"].IsDefined()) << out.yaml;
    EXPECT_TRUE(y["media"]["turned"]["transform"].IsDefined());
    EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
    // And the scene loads, the cloud baked in the world where pbrt-v4 puts it.
    auto scene = load_scene_file(write("c2.pbrt", R"(
LookAt 0 0 -5  0 0 0  0 1 0
Camera "perspective"
WorldBegin
Translate 1 0 0
MakeNamedMedium "sky" "string type" "cloud"
MediumInterface "sky" ""
Material "interface"
Shape "sphere" "float radius" 3
)"));
    ASSERT_EQ(scene->media.size(), 1u);
    ASSERT_NE(scene->media[0]->grid(), nullptr);
    const DensityGrid& g = *scene->media[0]->grid();
    EXPECT_NEAR(g.box.hi.y - g.box.lo.y, 1, 1e-9);
    EXPECT_NEAR(std::abs(g.box.hi.x - g.box.lo.x), 1, 1e-9);
    // Its points (i / 95 of the default 96^3) are pbrt-v4's density at the cloud's
    // points, there in the world.
    for (int i : {0, 19, 50, 95}) {
        double c = i / 95.0;
        // snell's view mirrors pbrt-v4's in x (pbrt_scene.h).
        EXPECT_NEAR(g.at_world(Point3(-(1 + c), c, 1 - c)),
                    cloud_density(Point3(c, c, 1 - c), CloudParams{}), 1e-6)
            << i;
    }
}

TEST_F(Pbrt, UniformGridMediaKeepPbrtsSamplePlacement) {
    // Two samples along x over p0 = (0,0,0) to p1 = (2,1,1), turned and moved. In
    // pbrt-v4 sample i sits at the centre of cell i and the density fades to zero past
    // the outer samples: at medium x = 0.5 it is sample 0's 1, at 1 half way to 3, at
    // 0.25 three quarters of sample 0's 1 (the rest toward the zero beyond it); in y and
    // z the one sample is at 0.5, and at y = 0.25 it is three quarters.
    std::string text = R"(
LookAt 0 0 -5  0 0 0  0 1 0
Camera "perspective"
WorldBegin
AttributeBegin
Translate 5 0 0
Rotate 30 0 1 0
MakeNamedMedium "smoke" "string type" "uniformgrid" "integer nx" 2 "integer ny" 1
    "integer nz" 1 "float density" [1 3] "point3 p0" [0 0 0] "point3 p1" [2 1 1]
    "rgb sigma_s" [1 1 1] "rgb sigma_a" [0 0 0]
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]
AttributeEnd
AttributeBegin
MediumInterface "smoke" ""
Material "interface"
Shape "sphere" "float radius" 20
AttributeEnd
)";
    YAML::Node y = YAML::Load(pbrt_scene(write("g.pbrt", text)).yaml);
    // The world the medium is placed in: the marker triangle's transform, the same
    // matrix.
    YAML::Node mat = y["objects"][0]["transform"][0]["matrix"];
    ASSERT_TRUE(mat.IsSequence()) << y["objects"][0];
    auto world = [&](double x, double yy, double z) {
        double p[3] = {x, yy, z}, w[3];
        for (int r = 0; r < 3; ++r)
            w[r] = mat[r * 4].as<double>() * p[0] + mat[r * 4 + 1].as<double>() * p[1] +
                   mat[r * 4 + 2].as<double>() * p[2] + mat[r * 4 + 3].as<double>();
        return Point3(w[0], w[1], w[2]);
    };
    auto scene = load_scene_file(write("g2.pbrt", text));
    ASSERT_EQ(scene->media.size(), 1u);
    const DensityGrid* g = scene->media[0]->grid();
    ASSERT_NE(g, nullptr);
    EXPECT_NEAR(g->at_world(world(0.5, 0.5, 0.5)), 1, 1e-6);
    EXPECT_NEAR(g->at_world(world(1.5, 0.5, 0.5)), 3, 1e-6);
    EXPECT_NEAR(g->at_world(world(1.0, 0.5, 0.5)), 2, 1e-6);
    EXPECT_NEAR(g->at_world(world(0.25, 0.5, 0.5)), 0.75, 1e-6);
    EXPECT_NEAR(g->at_world(world(1.5, 0.25, 0.5)), 2.25, 1e-6);
    // x 1.25 samples in (a quarter toward the zero past sample 1), z a quarter past 0.
    EXPECT_NEAR(g->at_world(world(1.75, 0.5, 0.75)), 0.75 * 3 * 0.75, 1e-6);
}

TEST_F(Pbrt, BadInputIsALocatedError) {
    // A measured material is snell's, its file read by the builder (shading/measured.h;
    // measured_test.cpp renders one), whose error points at the directive.
    std::string measured = error(
        "WorldBegin\nMaterial \"measured\" \"string filename\" \"bsdfs/paint.bsdf\"\n"
        "Shape \"sphere\"\n");
    EXPECT_NE(measured.find("bad.pbrt:3:"), std::string::npos)
        << measured;  // the shape using it
    EXPECT_NE(measured.find("measured.file: cannot load 'bsdfs/paint.bsdf'"),
              std::string::npos)
        << measured;
    // A whole number past int's range, reported as written, where it is written.
    EXPECT_NE(
        error("Film \"rgb\" \"integer xresolution\" 1e12\nWorldBegin\n")
            .find(
                "bad.pbrt:1:12: error: 'xresolution': 1e+12 is beyond the whole numbers"),
        std::string::npos);
    EXPECT_NE(error("WorldBegin\nMaterial \"measured\"\nShape \"sphere\"\n")
                  .find("measured: expected a \"string filename\""),
              std::string::npos);
    EXPECT_NE(error("WorldBegin\nShape \"sphere\"\nFrobnicate 1 2\n")
                  .find("bad.pbrt:3:1: error: unknown directive 'Frobnicate'"),
              std::string::npos);
    EXPECT_NE(
        error("WorldBegin\nShape \"sphere\" \"float radius\" [1\n").find("bad.pbrt:2:"),
        std::string::npos);
    EXPECT_NE(
        error("WorldBegin\nNamedMaterial \"nope\"\n").find("no material named 'nope'"),
        std::string::npos);
    EXPECT_NE(error("WorldBegin\nShape \"sphere\" \"float radius\" [one]\n")
                  .find("expected a number, found 'one'"),
              std::string::npos);
    EXPECT_NE(error("WorldBegin\nShape \"sphere\" \"floaty radius\" 1\n")
                  .find("unknown parameter type 'floaty'"),
              std::string::npos);
    EXPECT_NE(error("WorldBegin\nInclude \"missing.pbrt\"\n").find("cannot read"),
              std::string::npos);
    EXPECT_NE(error("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] "
                    "\"integer indices\" [0 1 7]\n")
                  .find("is not a vertex"),
              std::string::npos);
    EXPECT_NE(error("WorldBegin\nShape \"sphere\" \"string name\" \"open\n")
                  .find("does not end"),
              std::string::npos);
    EXPECT_NE(error("WorldBegin\nObjectBegin \"a\"\nAttributeEnd\nObjectEnd\n")
                  .find("AttributeEnd without a matching begin"),
              std::string::npos);
    EXPECT_NE(
        error("Scale 1e-200 1 1\nCamera \"perspective\"\nWorldBegin\nShape \"sphere\"\n")
            .find("singular"),
        std::string::npos);
    EXPECT_NE(error("WorldBegin\nMakeNamedMaterial \"\" \"string type\" \"diffuse\"\n")
                  .find("the name is empty"),
              std::string::npos);
    // What the YAML front end finds in the translation is reported at the directive
    // it came from: a shape's missing file, a named material's missing image, a light's
    // or a medium's bad value, an object inside ObjectBegin.
    EXPECT_NE(error("WorldBegin\nShape \"sphere\"\n\nShape \"plymesh\" \"string "
                    "filename\" \"nope.ply\"\n")
                  .find("bad.pbrt:4:7: error: mesh.file: cannot load 'nope.ply'"),
              std::string::npos);
    EXPECT_NE(error("WorldBegin\nTexture \"t\" \"spectrum\" \"imagemap\" \"string "
                    "filename\" \"nope.png\"\nMakeNamedMaterial \"m\" \"string type\" "
                    "\"diffuse\" \"texture reflectance\" \"t\"\nShape \"sphere\"\n")
                  .find("bad.pbrt:3:19: error: cannot read the image"),
              std::string::npos);
    EXPECT_NE(error("WorldBegin\nObjectBegin \"o\"\nShape \"sphere\"\nShape "
                    "\"plymesh\" \"string filename\" \"x.ply\"\nObjectEnd\n"
                    "ObjectInstance \"o\"\n")
                  .find("bad.pbrt:4:7: error:"),
              std::string::npos);
    EXPECT_NE(error("WorldBegin\nShape \"sphere\"\nMakeNamedMedium \"fog\" \"string "
                    "type\" \"homogeneous\" \"float g\" 3\n")
                  .find("bad.pbrt:3:17: error:"),
              std::string::npos);
    // Include of itself nests until the limit.
    std::string loop = write("loop.pbrt", "Include \"loop.pbrt\"\n");
    try {
        load_scene_file(loop);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("deeper than 32"), std::string::npos);
    }
}

}  // namespace
}  // namespace snell
