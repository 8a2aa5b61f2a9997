// Mitsuba 3 files as scenes: defaults and $substitution, includes, references,
// transforms, handedness (Mitsuba's is snell's), the mapping of sensors, BSDFs,
// emitters, shapes and media, and located errors.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <zlib.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "snell/image/image_io.h"
#include "snell/io/mesh_io.h"
#include "snell/io/mitsuba_scene.h"
#include "snell/io/scene_error.h"
#include "snell/io/scene_loader.h"
#include "snell/io/vol_reader.h"
#include "snell/lights/light.h"
#include "test_util.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

class Mitsuba : public test::FileTest {
  protected:
    YAML::Node yaml(const std::string& text) {
        return YAML::Load(mitsuba_scene(write("s.xml", text)).yaml);
    }
    std::string error(const std::string& text) { return load_error_of("bad.xml", text); }
};

const char* kSensor = R"(
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="16"/>
      <rfilter type="box"/></film>
  </sensor>)";

double half_mean(const Image& img, bool right) {
    double s = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width / 2; ++x)
            s += img.at(right ? img.width - 1 - x : x, y).g;
    return s;
}

// Mitsuba looks along +z with +x on the left, as snell's camera does: a glowing ball at
// +x is on the left of the image.
TEST_F(Mitsuba, PlusXIsOnTheLeftAsInMitsuba) {
    std::string s = std::string(R"(<scene version="3.0.0">
  <default name="spp" value="4"/>)") +
                    kSensor + R"(
  <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.1"/></bsdf>
  <shape type="sphere">
    <point name="center" x="1.2" y="0" z="0"/>
    <float name="radius" value="0.8"/>
    <emitter type="area"><rgb name="radiance" value="4, 4, 4"/></emitter>
  </shape>
  <shape type="sphere"><float name="radius" value="0.8"/><point name="center" value="-1.2 0 0"/>
    <ref id="grey"/></shape>
</scene>
)";
    auto scene = load_scene_file(write("balls.xml", s));
    Image img = test::render_scene(*scene);
    EXPECT_GT(half_mean(img, false), 10 * half_mean(img, true));
}

// scenes/cornell.xml is scenes/cornell.yaml as a Mitsuba 3 scene (its meshes in
// scenes/assets/cornell): the same image.
TEST(MitsubaFiles, TheCornellBoxRendersAsItsYamlTwin) {
    Image img[2];
    int k = 0;
    for (const char* f : {"/scenes/cornell.yaml", "/scenes/cornell.xml"}) {
        auto scene = load_scene_file(test::source_dir() + f);
        scene->options.width = scene->options.height = 32;
        scene->options.samples = 4;
        img[k++] = test::render_scene(*scene);
    }
    EXPECT_LT(test::max_difference(img[0], img[1]), 1e-9);
}

TEST_F(Mitsuba, SensorFilmIntegratorAndDefaultsMap) {
    YAML::Node y = yaml(R"(<scene version="3.0.0">
  <default name="spp" value="32"/>
  <default name="res" value="200"/>
  <integrator type="volpath"><integer name="max_depth" value="6"/></integrator>
  <sensor type="thinlens">
    <float name="fov" value="30"/>
    <string name="fov_axis" value="smaller"/>
    <float name="aperture_radius" value="0.05"/>
    <float name="focus_distance" value="4"/>
    <transform name="to_world">
      <translate x="1"/>
      <rotate y="1" angle="90"/>
    </transform>
    <sampler type="stratified"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="$res"/><integer name="height" value="100"/></film>
  </sensor>
  <shape type="cube"/>
</scene>
)");
    EXPECT_EQ(y["image"]["width"].as<int>(), 200);
    EXPECT_EQ(y["render"]["integrator"].as<std::string>(), "volpath");
    EXPECT_EQ(y["render"]["max_depth"].as<int>(), 4);  // Mitsuba counts vertices
    EXPECT_EQ(y["render"]["samples"].as<int>(), 32);
    EXPECT_EQ(y["render"]["sampler"].as<std::string>(), "stratified");
    EXPECT_EQ(y["render"]["filter"].as<std::string>(), "gaussian");  // Mitsuba's default
    // fov on the smaller side (the height): snell's horizontal one is wider.
    double want = 2 * std::atan(std::tan(15 * M_PI / 180) * 2) * 180 / M_PI;
    EXPECT_NEAR(y["camera"]["fov"].as<double>(), want, 1e-9);
    EXPECT_NEAR(y["camera"]["aperture"].as<double>(), 0.1, 1e-12);
    // Translated, then turned 90 degrees about +y: the eye at (0, 0, -1), looking +x.
    EXPECT_NEAR(y["camera"]["position"][2].as<double>(), -1, 1e-12);
    EXPECT_NEAR(y["camera"]["look_at"][0].as<double>(), 1, 1e-12);
}

// Without fov, Mitsuba's perspective camera has a 50 mm focal length in 35 mm film
// units: its fov spans the film's 36 x 24 mm diagonal (46.8 degrees), which at
// 768 x 576 is 38.2 degrees across.
TEST_F(Mitsuba, FocalLengthIsOverTheFilmsDiagonal) {
    YAML::Node y = yaml(R"(<scene version="3.0.0">
  <sensor type="perspective"/>
  <shape type="cube"/>
</scene>
)");
    double tan_d = std::sqrt(36.0 * 36 + 24 * 24) / 100, aspect = 768.0 / 576;
    double want =
        2 * std::atan(tan_d * aspect / std::sqrt(1 + aspect * aspect)) * 180 / M_PI;
    EXPECT_NEAR(y["camera"]["fov"].as<double>(), want, 1e-9);
    EXPECT_NEAR(want, 38.18, 0.01);
}

TEST_F(Mitsuba, BsdfsEmittersShapesAndMediaMap) {
    write("more.xml", R"(<scene version="3.0.0">
  <bsdf type="roughconductor" id="gold"><string name="material" value="Au"/>
    <float name="alpha" value="0.2"/><string name="distribution" value="ggx"/></bsdf>
</scene>)");
    YAML::Node y = yaml(R"(<scene version="3.0.0">
  <include filename="more.xml"/>
  <bsdf type="dielectric" id="water"><string name="int_ior" value="water"/></bsdf>
  <bsdf type="twosided" id="plastic">
    <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.2, 0.3, 0.4"/>
      <float name="alpha" value="0.05"/></bsdf>
  </bsdf>
  <bsdf type="blendbsdf" id="blend"><float name="weight" value="0.25"/>
    <ref id="gold"/><bsdf type="diffuse"/></bsdf>
  <bsdf type="conductor" id="mirror"/>
  <bsdf type="roughdielectric" id="frosted"><float name="alpha" value="0.3"/></bsdf>
  <bsdf type="mask" id="leaf"><float name="opacity" value="0.3"/><bsdf type="diffuse"/></bsdf>
  <emitter type="point"><point name="position" value="1, 2, 3"/><rgb name="intensity" value="5"/></emitter>
  <emitter type="spot"><transform name="to_world"><lookat origin="0,5,0" target="0,0,0" up="1,0,0"/></transform>
    <float name="cutoff_angle" value="30"/><rgb name="intensity" value="2"/></emitter>
  <emitter type="directional"><vector name="direction" value="0, -1, 0"/><rgb name="irradiance" value="3"/></emitter>
  <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
  <medium type="homogeneous" id="smoke"><rgb name="sigma_t" value="2"/><rgb name="albedo" value="0.5"/>
    <phase type="hg"><float name="g" value="0.4"/></phase></medium>
  <shape type="sphere"><ref id="water"/><ref name="interior" id="smoke"/></shape>
  <shape type="rectangle"><ref id="plastic"/></shape>
  <shape type="disk"><ref id="blend"/></shape>
  <shape type="cylinder"><point name="p0" value="0 0 0"/><point name="p1" value="0 0 2"/><ref id="mirror"/></shape>
  <shape type="shapegroup" id="g"><shape type="cube"/></shape>
  <shape type="instance"><ref id="g"/><transform name="to_world"><translate x="3"/></transform></shape>
</scene>
)");
    YAML::Node m = y["materials"];
    EXPECT_EQ(m["gold"]["metal"].as<std::string>(), "Au");
    EXPECT_NEAR(m["gold"]["roughness"].as<double>(), 0.2, 1e-12);
    EXPECT_FALSE(m["gold"]["distribution"].IsDefined());  // GGX, snell's default
    // Mitsuba's default distribution is Beckmann's.
    EXPECT_EQ(m["frosted"]["distribution"].as<std::string>(), "beckmann");
    EXPECT_EQ(m["leaf"]["type"].as<std::string>(), "diffuse");
    EXPECT_NEAR(m["leaf"]["alpha"].as<double>(), 0.3, 1e-12);  // a stochastic cut-out
    EXPECT_NEAR(m["water"]["ior"].as<double>(), 1.333, 1e-12);
    EXPECT_EQ(m["plastic"]["type"].as<std::string>(), "plastic");
    EXPECT_EQ(m["blend"]["type"].as<std::string>(), "mix");
    EXPECT_NEAR(m["blend"]["amount"].as<double>(), 0.25, 1e-12);
    EXPECT_EQ(m["mirror"]["type"].as<std::string>(), "phong");
    YAML::Node l = y["lights"];
    ASSERT_EQ(l.size(), 4u);
    EXPECT_EQ(l[0]["type"].as<std::string>(), "point");
    EXPECT_NEAR(l[0]["position"][0].as<double>(), 1, 1e-12);  // not mirrored
    EXPECT_EQ(l[1]["type"].as<std::string>(), "spot");
    EXPECT_NEAR(l[1]["direction"][1].as<double>(), -1, 1e-12);
    EXPECT_NEAR(l[1]["inner_angle"].as<double>(), 22.5, 1e-12);
    EXPECT_EQ(l[2]["type"].as<std::string>(), "directional");
    EXPECT_EQ(l[3]["type"].as<std::string>(), "environment");
    EXPECT_NEAR(y["media"]["smoke"]["sigma_s"][0].as<double>(), 1, 1e-12);
    EXPECT_NEAR(y["media"]["smoke"]["g"].as<double>(), 0.4, 1e-12);
    YAML::Node o = y["objects"];
    ASSERT_EQ(o.size(), 5u);
    EXPECT_EQ(o[0]["interior"].as<std::string>(), "smoke");
    EXPECT_EQ(o[1]["type"].as<std::string>(), "mesh");
    EXPECT_EQ(o[3]["type"].as<std::string>(), "cylinder");
    EXPECT_NEAR(o[3]["height"].as<double>(), 2, 1e-12);
    EXPECT_EQ(o[4]["type"].as<std::string>(), "instance");
    // And it builds.
    auto scene = load_scene_file((dir_ / "s.xml").string());
    EXPECT_EQ(scene->lights.size(), 4u);
}

// A film's crop (crop_offset_x/y, crop_width/height): the image rendered is that part.
TEST_F(Mitsuba, FilmCropsCropTheImage) {
    auto scene = load_scene_file(write("crop.xml", R"(<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm">
      <integer name="width" value="40"/>
      <integer name="height" value="30"/>
      <integer name="crop_offset_x" value="6"/>
      <integer name="crop_offset_y" value="4"/>
      <integer name="crop_width" value="20"/>
      <integer name="crop_height" value="10"/>
    </film>
  </sensor>
  <shape type="sphere"/>
</scene>
)"));
    EXPECT_EQ(scene->options.width, 20);
    EXPECT_EQ(scene->options.height, 10);
    EXPECT_EQ(scene->options.crop.x0, 6);
    EXPECT_EQ(scene->options.crop.y0, 4);
    EXPECT_EQ(scene->options.crop.full_width, 40);
    for (const std::string& w : scene->warnings) EXPECT_EQ(w.find("crop"), w.npos) << w;
}

TEST_F(Mitsuba, BadInputIsALocatedError) {
    std::string huge = error(
        "<scene version=\"3.0.0\">\n  <sensor type=\"perspective\">\n    <film "
        "type=\"hdrfilm\">"
        "<integer name=\"width\" value=\"1e12\"/></film>\n  </sensor>\n</scene>\n");
    EXPECT_NE(huge.find("bad.xml:3:"), std::string::npos) << huge;
    EXPECT_NE(huge.find("'width': 1e+12 is out of range"), std::string::npos) << huge;
    // A measured BSDF becomes snell's, whose file the builder reads (measured_test.cpp
    // renders one); its error points at the element.
    std::string measured = error(
        "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n    <bsdf "
        "type=\"measured\"><string name=\"filename\" value=\"paint.bsdf\"/></bsdf>\n"
        "  </shape>\n</scene>\n");
    EXPECT_NE(measured.find("bad.xml:2:"), std::string::npos) << measured;  // its shape
    EXPECT_NE(measured.find("measured.file: cannot load 'paint.bsdf'"), std::string::npos)
        << measured;
    EXPECT_NE(error("<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n</scene>\n")
                  .find("bad.xml:3:"),
              std::string::npos);
    EXPECT_NE(
        error(
            "<scene version=\"3.0.0\">\n  <shape type=\"sphere\"><float name=\"radius\" "
            "value=\"$r\"/></shape>\n</scene>\n")
            .find("bad.xml:2:25: error: '$r' has no <default"),
        std::string::npos);
    EXPECT_NE(error("<scene version=\"3.0.0\">\n  <shape type=\"sphere\"><ref "
                    "id=\"nope\"/></shape>\n"
                    "</scene>\n")
                  .find("no <bsdf> with id 'nope'"),
              std::string::npos);
    EXPECT_NE(error("<scene version=\"3.0.0\">\n  <shape type=\"cube\"><transform "
                    "name=\"to_world\">"
                    "<shear x=\"1\"/></transform></shape>\n</scene>\n")
                  .find("unknown operation <shear>"),
              std::string::npos);
    EXPECT_NE(
        error(
            "<scene version=\"3.0.0\">\n  <shape type=\"sphere\"><float name=\"radius\" "
            "value=\"big\"/></shape>\n</scene>\n")
            .find("expected numbers, found 'big'"),
        std::string::npos);
    EXPECT_NE(
        error(
            "<scene version=\"3.0.0\">\n  <shape type=\"sphere\"><point name=\"center\" "
            "x=\"\"/></shape>\n</scene>\n")
            .find("'x': expected a number"),
        std::string::npos);
    EXPECT_NE(error("<notascene/>\n").find("expected a <scene>"), std::string::npos);
    EXPECT_NE(error("<scene version=\"3.0.0\">\n  <include "
                    "filename=\"missing.xml\"/>\n</scene>\n")
                  .find("cannot read"),
              std::string::npos);
    // What the YAML front end finds in the translation is reported at the element it
    // came from: a shape's missing image, a named BSDF's.
    EXPECT_NE(error("<scene version=\"3.0.0\">\n  <shape type=\"sphere\"/>\n  <shape "
                    "type=\"sphere\">\n    <bsdf type=\"diffuse\"><texture "
                    "type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" "
                    "value=\"nope.png\"/></texture></bsdf>\n  </shape>\n</scene>\n")
                  .find("bad.xml:3:4: error: cannot read the image"),
              std::string::npos);
    EXPECT_NE(error("<scene version=\"3.0.0\">\n  <bsdf type=\"diffuse\" id=\"b\">"
                    "<texture type=\"bitmap\" name=\"reflectance\"><string "
                    "name=\"filename\" value=\"nope.png\"/></texture></bsdf>\n  "
                    "<shape type=\"sphere\"><ref id=\"b\"/></shape>\n</scene>\n")
                  .find("bad.xml:2:4: error: cannot read the image"),
              std::string::npos);
}

// An envmap faces where Mitsuba 3 faces it: its texel (u, v) is the direction
// (sin 2pi u sin pi v, cos pi v, -cos 2pi u sin pi v) in the emitter's frame, then
// to_world: a bright texel, seen along that direction turned by to_world.
TEST_F(Mitsuba, EnvmapsFaceWhereMitsubaFacesThem) {
    Image sky(8, 4);
    for (Color& c : sky.pixels) c = Color(0.1);
    sky.at(2, 1) = Color(5, 4, 3);
    write_image(sky, (dir_ / "sky.exr").string());
    auto scene = load_scene_file(write("env.xml", std::string(R"(<scene version="3.0.0">
  <default name="spp" value="4"/>)") + kSensor + R"(
  <emitter type="envmap"><string name="filename" value="sky.exr"/>
    <transform name="to_world"><rotate y="1" angle="90"/></transform></emitter>
  <shape type="sphere"><float name="radius" value="0.1"/></shape>
</scene>)"));
    scene->prepare();
    const EnvironmentLight* env = nullptr;
    for (const auto& l : scene->transport_lights())
        if (auto* e = dynamic_cast<const EnvironmentLight*>(l)) env = e;
    ASSERT_NE(env, nullptr);
    double u = 2.5 / 8, v = 1.5 / 4, th = kPi * v, ph = 2 * kPi * u;
    Vector3 local(std::sin(ph) * std::sin(th), std::cos(th),
                  -std::cos(ph) * std::sin(th));
    Vector3 world = Transform::rotate(90, Vector3(0, 1, 0))(local);
    Color c = env->radiance(world);
    EXPECT_NEAR(c.r, 5, 1e-6);
    EXPECT_NEAR(c.b, 3, 1e-6);
    EXPECT_NEAR(env->radiance(-world).r, 0.1, 1e-6);
}

// A Mitsuba serialized file written here: meshes as Mitsuba's serializer lays them out
// (the zlib stream after a 0x041C header), then the table of offsets and the count.
struct SerializedMesh {
    bool dbl = false, normals = false, uvs = false;
    std::vector<std::array<double, 3>> p, n;
    std::vector<std::array<double, 2>> uv;
    std::vector<std::array<uint32_t, 3>> tri;
};
std::string serialized_file(const std::vector<SerializedMesh>& meshes, int version) {
    std::string out;
    std::vector<uint64_t> offsets;
    auto put = [](std::string* s, const auto& v) {
        s->append(reinterpret_cast<const char*>(&v), sizeof v);
    };
    for (const SerializedMesh& m : meshes) {
        offsets.push_back(out.size());
        put(&out, uint16_t(0x041C));
        put(&out, uint16_t(version));
        std::string raw;
        uint32_t flags =
            (m.normals ? 1 : 0) | (m.uvs ? 2 : 0) | (m.dbl ? 0x2000 : 0x1000);
        put(&raw, flags);
        if (version == 4) raw += std::string("mesh") + '\0';
        put(&raw, uint64_t(m.p.size()));
        put(&raw, uint64_t(m.tri.size()));
        auto real = [&](double v) {
            if (m.dbl)
                put(&raw, v);
            else
                put(&raw, float(v));
        };
        for (const auto& v : m.p) real(v[0]), real(v[1]), real(v[2]);
        if (m.normals)
            for (const auto& v : m.n) real(v[0]), real(v[1]), real(v[2]);
        if (m.uvs)
            for (const auto& v : m.uv) real(v[0]), real(v[1]);
        for (const auto& t : m.tri) put(&raw, t);
        uLongf size = compressBound(raw.size());
        std::string z(size, '\0');
        compress(reinterpret_cast<Bytef*>(z.data()), &size,
                 reinterpret_cast<const Bytef*>(raw.data()), raw.size());
        out += z.substr(0, size);
    }
    for (uint64_t o : offsets) {
        if (version == 4)
            put(&out, o);
        else
            put(&out, uint32_t(o));
    }
    put(&out, uint32_t(meshes.size()));
    return out;
}

// Mitsuba's serialized meshes: each of a file's meshes by its shape_index, in versions 3
// and 4, in floats or doubles, with normals and uvs; through Mitsuba's <shape
// type="serialized">; and damaged files as errors that name the file.
TEST_F(Mitsuba, SerializedMeshesReadByTheirIndex) {
    SerializedMesh tri;
    tri.p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    tri.tri = {{0, 1, 2}};
    SerializedMesh quad;
    quad.dbl = quad.normals = quad.uvs = true;
    quad.p = {{0, 0, 1}, {2, 0, 1}, {2, 2, 1}, {0, 2, 1}};
    quad.n = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    quad.uv = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    quad.tri = {{0, 1, 2}, {0, 2, 3}};
    for (int version : {3, 4}) {
        SCOPED_TRACE(version);
        std::string path = write("m.serialized", serialized_file({tri, quad}, version));
        MeshData a = read_serialized(path, path, 0, false);
        ASSERT_EQ(a.positions.size(), 3u);
        EXPECT_EQ(a.positions[1], Point3(1, 0, 0));
        EXPECT_TRUE(a.normals.empty());
        MeshData b = read_serialized(path, path, 1, false);
        ASSERT_EQ(b.indices.size(), 2u);
        EXPECT_EQ(b.positions[2], Point3(2, 2, 1));
        EXPECT_EQ(b.normals[3], Normal3(0, 0, 1));
        EXPECT_EQ(b.uvs[2].x, 1);
        EXPECT_EQ(b.indices[1][2], 3u);
        EXPECT_TRUE(read_serialized(path, path, 1, true).normals.empty());
        auto err = [&](int index) {
            try {
                read_serialized(path, path, index, false);
            } catch (const MeshError& e) {
                return std::string(e.what());
            }
            return std::string();
        };
        EXPECT_NE(err(2).find("shape_index 2 is out of range (the file has 2 meshes)"),
                  std::string::npos);
    }
    YAML::Node y = yaml(std::string(R"(<scene version="3.0.0">
  <default name="spp" value="4"/>)") +
                        kSensor + R"(
  <shape type="serialized"><string name="filename" value="m.serialized"/>
    <integer name="shape_index" value="1"/><boolean name="face_normals" value="true"/></shape>
</scene>)");
    EXPECT_EQ(y["objects"][0]["shape_index"].as<int>(), 1);
    EXPECT_FALSE(y["objects"][0]["smooth"].as<bool>());
    auto scene = load_scene_file((dir_ / "s.xml").string());
    EXPECT_EQ(scene->triangle_count(), 2u);
    std::string good = serialized_file({quad}, 4);
    auto bad = [&](const std::string& bytes) {
        std::string p = write("bad.serialized", bytes);
        try {
            read_serialized(p, p, 0, false);
        } catch (const MeshError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(bad("abcd").find("bad.serialized: error: not a Mitsuba serialized mesh"),
              std::string::npos);
    std::string v5 = good;
    v5[2] = 5;
    EXPECT_NE(bad(v5).find("version 5 is not read"), std::string::npos);
    EXPECT_NE(bad(good.substr(0, 30)).find("error:"), std::string::npos);
    // A table entry pointing anywhere (here 2^64 - 1) is refused, not followed.
    std::string wild = serialized_file({tri, quad}, 4);
    const uint64_t far = ~uint64_t(0);
    wild.replace(wild.size() - 4 - 8, 8, reinterpret_cast<const char*>(&far), 8);
    {
        std::string p = write("wild.serialized", wild);
        try {
            read_serialized(p, p, 1, false);
            ADD_FAILURE() << "followed an offset past the file";
        } catch (const MeshError& e) {
            EXPECT_NE(std::string(e.what()).find("has no 0x041C header at its offset"),
                      std::string::npos)
                << e.what();
        }
    }
    std::string flipped = good;
    for (size_t i = 10; i < 40; ++i) flipped[i] = char(flipped[i] ^ 0x33);
    EXPECT_NE(bad(flipped).find("error:"), std::string::npos);
}

// A heterogeneous medium's gridvolume is snell's grid medium over the .vol file: its
// voxels' values at their centres in the unit cube (or the file's box, with
// use_grid_bbox), placed by the volume's to_world; sigma_t times the scale, split by the
// albedo.
TEST_F(Mitsuba, HeterogeneousMediaReadGridVolumes) {
    DensityGrid g;
    g.nx = 3, g.ny = 2, g.nz = 2;
    g.box = Bounds3(Point3(-4, -1, 0), Point3(2, 1, 4));
    for (int i = 0; i < 12; ++i) g.values.push_back(float(1 + i));
    ASSERT_EQ(write_mitsuba_vol((dir_ / "smoke.vol").string(), g), "");
    auto scene_text = [](const std::string& volume_extra, const std::string& albedo) {
        return R"(<scene version="3.0.0">
  <medium type="heterogeneous" id="smoke">
    <volume name="sigma_t" type="gridvolume"><string name="filename" value="smoke.vol"/>
      <transform name="to_world"><scale value="2"/><rotate y="1" angle="90"/>
        <translate x="1"/></transform>)" +
               volume_extra + R"(</volume>
    )" + albedo +
               R"(
    <float name="scale" value="3"/><phase type="isotropic"/>
  </medium>
  <sensor type="perspective"/>
  <shape type="cube"><transform name="to_world"><scale value="5"/></transform>
    <bsdf type="null"/><ref name="interior" id="smoke"/></shape>
</scene>)";
    };
    MitsubaSceneText out = mitsuba_scene(
        write("h.xml", scene_text("", R"(<float name="albedo" value="0.9"/>)")));
    YAML::Node y = YAML::Load(out.yaml);
    YAML::Node m = y["media"]["smoke"];
    ASSERT_TRUE(m.IsDefined()) << out.yaml;
    EXPECT_EQ(m["type"].as<std::string>(), "grid");
    EXPECT_NE(m["file"].as<std::string>().find("smoke.vol"), std::string::npos);
    EXPECT_NEAR(m["sigma_s"][0].as<double>(), 2.7, 1e-12);
    EXPECT_NEAR(m["sigma_a"][0].as<double>(), 0.3, 1e-12);
    EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
    EXPECT_EQ(y["objects"][0]["material"]["type"].as<std::string>(), "interface");
    auto scene = load_scene_file((dir_ / "h.xml").string());
    const DensityGrid* grid = scene->find_medium("smoke")->grid();
    ASSERT_NE(grid, nullptr);
    // Voxel (i, j, k)'s centre in the unit cube, scaled by 2, turned 90 degrees about y
    // (x to -z) and moved 1 along x.
    auto world = [](double x, double y, double z) {
        return Point3(2 * z + 1, 2 * y, -2 * x);
    };
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 3; ++i)
                EXPECT_NEAR(
                    grid->at_world(world((i + 0.5) / 3, (j + 0.5) / 2, (k + 0.5) / 2)),
                    1 + i + 3 * (j + 2 * k), 1e-5)
                    << i << " " << j << " " << k;
    // Held to the cube's faces, nothing beyond them.
    EXPECT_NEAR(grid->at_world(world(0.02, 0.1, 0.1)), 1, 1e-5);
    EXPECT_EQ(grid->at_world(world(-0.02, 0.1, 0.1)), 0);
    // use_grid_bbox: the file's box instead of the unit cube.
    scene = load_scene_file(write(
        "b.xml", scene_text(R"(<boolean name="use_grid_bbox" value="true"/>)", "")));
    grid = scene->find_medium("smoke")->grid();
    ASSERT_NE(grid, nullptr);
    EXPECT_NEAR(grid->at_world(world(-4 + 1, -0.5, 1)), 1, 1e-5);  // voxel (0, 0, 0)
    // An albedo grid and nearest filtering are warned about.
    out = mitsuba_scene(write(
        "w.xml",
        scene_text(
            R"(<string name="filter_type" value="nearest"/>)",
            R"(<volume name="albedo" type="gridvolume"><string name="filename" value="smoke.vol"/></volume>)")));
    std::string all;
    for (const std::string& w : out.warnings) all += w + "\n";
    EXPECT_NE(all.find("filter_type 'nearest'"), std::string::npos) << all;
    EXPECT_NE(all.find("a gridvolume for 'albedo' is not read"), std::string::npos)
        << all;
    // A damaged file is an error at the medium.
    std::ofstream(dir_ / "smoke.vol", std::ios::binary) << "VOX";
    std::string e = error(scene_text("", ""));
    EXPECT_NE(e.find("not a Mitsuba volume file"), std::string::npos) << e;
}

// The .vol reader takes back what its writer wrote and names what is wrong with a
// damaged file.
TEST_F(Mitsuba, VolFilesRoundTripAndDamagedOnesAreRefused) {
    DensityGrid g;
    g.nx = 2, g.ny = 3, g.nz = 1;
    g.box = Bounds3(Point3(0, 0, 0), Point3(1, 2, 3));
    g.values = {0, 1, 2, 3, 4.5f, 5};
    std::string path = (dir_ / "g.vol").string();
    ASSERT_EQ(write_mitsuba_vol(path, g), "");
    DensityGrid r;
    ASSERT_EQ(read_mitsuba_vol(path, 1000, &r), "");
    EXPECT_EQ(r.nx, 2);
    EXPECT_EQ(r.ny, 3);
    EXPECT_EQ(r.nz, 1);
    EXPECT_EQ(r.values, g.values);
    EXPECT_EQ(r.box.hi, Point3(1, 2, 3));
    EXPECT_EQ(r.layout, DensityGrid::Layout::kVoxels);
    EXPECT_EQ(r.max_value, 5);
    // Through the scene format: at voxel centres (Mitsuba 3), or with layout: corners
    // at points spanning the box (Mitsuba 0.6).
    for (std::string layout : {"", ", layout: corners"}) {
        auto scene = test::scene_from(
            "version: 1\ncamera: {position: [0, 0, 9], look_at: [0, 0, 0]}\n"
            "media: {m: {type: grid, sigma_s: 1, file: " +
            path + layout + "}}\nobjects: [{type: sphere, radius: 20, interior: m}]\n");
        const DensityGrid* grid = scene->find_medium("m")->grid();
        ASSERT_NE(grid, nullptr);
        // Value 4.5 is point (0, 2) of the 2 x 3 x 1 grid over [0, 1] x [0, 2] x [0, 3].
        Point3 at = layout.empty() ? Point3(0.25, 5 / 3.0, 1.5) : Point3(0, 2, 1.5);
        EXPECT_NEAR(grid->at_world(at), 4.5, 1e-5) << layout;
    }
    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto why = [&](std::string b, uint64_t max_voxels = 1000) {
        std::string p = (dir_ / "bad.vol").string();
        std::ofstream(p, std::ios::binary) << b;
        DensityGrid x;
        return read_mitsuba_vol(p, max_voxels, &x);
    };
    auto with = [&](size_t at, int32_t v) {
        std::string b = bytes;
        std::memcpy(b.data() + at, &v, 4);
        return b;
    };
    EXPECT_NE(why("VOX").find("must begin with \"VOL\""), std::string::npos);
    std::string v2 = bytes;
    v2[3] = 2;
    EXPECT_NE(why(v2).find("version 2"), std::string::npos);
    EXPECT_NE(why(bytes.substr(0, 30)).find("header is cut short"), std::string::npos);
    EXPECT_NE(why(with(4, 2)).find("encoding 2"), std::string::npos);
    EXPECT_NE(why(with(8, 0)).find("a resolution of 0"), std::string::npos);
    EXPECT_NE(why(with(20, 3)).find("3 channels"), std::string::npos);
    EXPECT_NE(why(bytes, 5).find("more than the memory limit"), std::string::npos);
    EXPECT_NE(why(bytes.substr(0, bytes.size() - 1)).find("holds fewer than the 6"),
              std::string::npos);
    EXPECT_NE(why(with(12, 1 << 10), 1 << 20).find("holds fewer"), std::string::npos);
    float neg = -1;
    std::string b = bytes;
    std::memcpy(b.data() + 48 + 4, &neg, 4);
    EXPECT_NE(why(b).find("value 1 is negative"), std::string::npos);
}

}  // namespace
}  // namespace snell
