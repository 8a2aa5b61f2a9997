// glTF 2.0: the Khronos samples in tests/data/gltf (their README names sources and
// licences) and small files written here, byte by byte, for each feature and each
// mistake a file can make.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "snell/image/image_io.h"
#include "snell/io/gltf_reader.h"
#include "snell/io/gltf_scene.h"
#include "snell/io/scene_error.h"
#include "snell/io/scene_loader.h"
#include "snell/lights/light.h"
#include "snell/render/renderer.h"
#include "test_util.h"

namespace snell {
namespace {

std::string data(const std::string& name) {
    return test::source_dir() + "/tests/data/gltf/" + name;
}

std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* k =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= bytes[i + 2];
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? k[v & 63] : '=';
    }
    return out;
}

// A buffer being filled with little-endian values.
struct Bytes {
    std::vector<unsigned char> b;
    template <typename T>
    size_t put(std::initializer_list<T> values) {
        size_t at = b.size();
        for (T v : values) {
            unsigned char raw[sizeof(T)];
            std::memcpy(raw, &v, sizeof(T));
            b.insert(b.end(), raw, raw + sizeof(T));
        }
        while (b.size() % 4) b.push_back(0);
        return at;
    }
    std::string uri() const {
        return "data:application/octet-stream;base64," + base64(b);
    }
};

std::string write_temp(const std::string& name, const std::string& text) {
    std::string path = test::temp_dir() + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// A unit quad in the xy plane (two triangles) with uvs, and the rest of a file around
// it: `extra_top` is spliced into the top-level object, `prim_extra` into the
// primitive, `node_extra` into the node.
std::string quad_gltf(const std::string& extra_top = "",
                      const std::string& prim_extra = "",
                      const std::string& node_extra = "", int index_type = 5123) {
    Bytes buf;
    size_t pos = buf.put<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    size_t uv = buf.put<float>({0, 1, 1, 1, 1, 0, 0, 0});
    size_t idx = index_type == 5121   ? buf.put<uint8_t>({0, 1, 2, 0, 2, 3})
                 : index_type == 5123 ? buf.put<uint16_t>({0, 1, 2, 0, 2, 3})
                                      : buf.put<uint32_t>({0, 1, 2, 0, 2, 3});
    size_t isz = index_type == 5121 ? 1 : index_type == 5123 ? 2 : 4;
    std::ostringstream s;
    s << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
"nodes": [{"mesh": 0)"
      << node_extra << R"(}],
"meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2)"
      << prim_extra << R"(}]}],
"accessors": [
 {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
 {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
 {"bufferView": 2, "componentType": )"
      << index_type << R"(, "count": 6, "type": "SCALAR"}],
"bufferViews": [
 {"buffer": 0, "byteOffset": )"
      << pos << R"(, "byteLength": 48},
 {"buffer": 0, "byteOffset": )"
      << uv << R"(, "byteLength": 32},
 {"buffer": 0, "byteOffset": )"
      << idx << R"(, "byteLength": )" << 6 * isz << R"(}],
"buffers": [{"byteLength": )"
      << buf.b.size() << R"(, "uri": ")" << buf.uri() << "\"}]" << extra_top << "}";
    return s.str();
}

TEST(Gltf, TwoNodesShareOneMeshEachWithItsTransform) {
    GltfAsset a = read_gltf(data("SimpleMeshes.gltf"), "SimpleMeshes.gltf");
    ASSERT_EQ(a.mesh.indices.size(), 2u);
    ASSERT_EQ(a.node_faces.size(), 2u);
    Bounds3 b;
    for (const Point3& p : a.mesh.positions) b.extend(p);
    // The triangle (0,0,0) (1,0,0) (0,1,0), and again translated by [1, 0, 0].
    EXPECT_EQ(b.lo, Point3(0, 0, 0));
    EXPECT_EQ(b.hi, Point3(2, 1, 0));
    EXPECT_EQ(a.mesh.positions[3 + 0], Point3(1, 0, 0));
}

TEST(Gltf, SparseAccessorsReplaceTheirElements) {
    GltfAsset a = read_gltf(data("SimpleSparseAccessor.gltf"), "s.gltf");
    // The accessor's declared bounds hold for the substituted values (glTF 3.6.2.3):
    // min [0, 0, 0], max [6, 4, 0]; without the substitution every y is at most 1.
    Bounds3 b;
    for (const Point3& p : a.mesh.positions) b.extend(p);
    EXPECT_EQ(b.lo, Point3(0, 0, 0));
    EXPECT_EQ(b.hi, Point3(6, 4, 0));
    EXPECT_EQ(a.mesh.indices.size(), 12u);
}

TEST(Gltf, EveryArrowOfTheOrientationTestPointsAtItsTarget) {
    // Quaternion rotations (ArrowX1/Y1/Z1) and matrices (ArrowX2/Y2/Z2): each arrow (the
    // direction from its node's origin to its centroid) must point at the centroid of
    // the target of the same name, which is baked in world space. A transposed rotation
    // misses by twice the arrow's angle, 20 degrees or more;
    // the centroids of the correct file agree to within 6.
    GltfAsset a = read_gltf(data("OrientationTest.glb"), "o.glb");
    auto faces = [&](const std::string& name) {
        for (const auto& f : a.node_faces)
            if (f.node == name) return f;
        ADD_FAILURE() << "no node " << name;
        return GltfAsset::NodeFaces{};
    };
    const char* axes[] = {"X1", "X2", "Y1", "Y2", "Z1", "Z2"};
    for (const char* ax : axes) {
        auto arrow = faces(std::string("Arrow") + ax),
             target = faces(std::string("Target") + ax);
        ASSERT_GT(arrow.count, 0u);
        ASSERT_GT(target.count, 0u);
        // The node's origin: the arrows sit 5 from the centre along their axis.
        int axis = ax[0] - 'X';
        Point3 origin(0, 0, 0);
        origin[axis] = ax[1] == '1' ? 5 : -5;
        auto centroid = [&](const GltfAsset::NodeFaces& nf) {
            Vector3 c;
            double n = 0;
            for (uint32_t f = nf.first; f < nf.first + nf.count; ++f)
                for (uint32_t v : a.mesh.indices[f])
                    c += a.mesh.positions[v] - Point3(0, 0, 0), n += 1;
            return Point3(c / n);
        };
        // The arrow's body runs from its node's origin toward its point.
        Point3 tip = centroid(arrow), aim = centroid(target);
        double cosine = dot(normalize(tip - origin), normalize(aim - origin));
        EXPECT_GT(cosine, std::cos(8 * kPi / 180)) << "Arrow" << ax;
    }
}

TEST(Gltf, IndicesOfEveryWidthAndStripsAndFansGiveTheSameQuad) {
    for (int type : {5121, 5123, 5125}) {
        std::string p = write_temp("quad.gltf", quad_gltf("", "", "", type));
        GltfAsset a = read_gltf(p, "quad.gltf");
        ASSERT_EQ(a.mesh.indices.size(), 2u) << type;
        EXPECT_EQ(a.mesh.indices[1], (std::array<uint32_t, 3>{0, 2, 3}));
    }
    // Mode 5 (strip) over indices 0 1 2 0 2 3 makes four triangles; mode 6 (fan) four.
    for (int mode : {5, 6}) {
        std::string p =
            write_temp("quad.gltf", quad_gltf("", ", \"mode\": " + std::to_string(mode)));
        GltfAsset a = read_gltf(p, "quad.gltf");
        EXPECT_EQ(a.mesh.indices.size(), 4u) << mode;
    }
    // Points are skipped with a warning, not an error.
    std::string p = write_temp("quad.gltf", quad_gltf("", ", \"mode\": 0"));
    GltfAsset a = read_gltf(p, "quad.gltf");
    EXPECT_TRUE(a.mesh.indices.empty());
    EXPECT_FALSE(a.warnings.empty());
}

TEST(Gltf, TranslationRotationScaleComposeAsTRS) {
    // Rotation by 90 degrees about z (quaternion [0, 0, sin 45, cos 45]), scale 2,
    // translation [10, 0, 0]: the vertex (1, 0, 0) lands at (10, 2, 0).
    double h = std::sqrt(0.5);
    std::ostringstream node;
    node << ", \"translation\": [10, 0, 0], \"rotation\": [0, 0, " << h << ", " << h
         << "], \"scale\": [2, 2, 2]";
    GltfAsset a =
        read_gltf(write_temp("q.gltf", quad_gltf("", "", node.str())), "q.gltf");
    Point3 p = a.mesh.positions[1];
    EXPECT_NEAR(p.x, 10, 1e-12);
    EXPECT_NEAR(p.y, 2, 1e-12);
    // The same as a column-major matrix.
    GltfAsset m = read_gltf(
        write_temp(
            "m.gltf",
            quad_gltf("", "", ", \"matrix\": [0,2,0,0, -2,0,0,0, 0,0,2,0, 10,0,0,1]")),
        "m.gltf");
    for (size_t i = 0; i < 4; ++i) {
        EXPECT_NEAR(m.mesh.positions[i].x, a.mesh.positions[i].x, 1e-12);
        EXPECT_NEAR(m.mesh.positions[i].y, a.mesh.positions[i].y, 1e-12);
    }
    // A mirroring node keeps the faces' winding outward: the normal stays +z.
    GltfAsset r = read_gltf(
        write_temp("r.gltf", quad_gltf("", "", ", \"scale\": [-1, 1, 1]")), "r.gltf");
    const auto& f = r.mesh.indices[0];
    Vector3 n = cross(r.mesh.positions[f[1]] - r.mesh.positions[f[0]],
                      r.mesh.positions[f[2]] - r.mesh.positions[f[0]]);
    EXPECT_GT(n.z, 0);
}

// A 2x2 PNG: red, green (top row), blue, white (bottom row), sRGB-encoded.
std::string two_by_two_png() {
    Image im(2, 2);
    im.at(0, 0) = Color(1, 0, 0);
    im.at(1, 0) = Color(0, 1, 0);
    im.at(0, 1) = Color(0, 0, 1);
    im.at(1, 1) = Color(1, 1, 1);
    write_image(im, test::temp_dir() + "/texels.png");
    return "texels.png";  // beside the glTF file: URIs are relative
}

std::string textured(const std::string& texture_info, const std::string& sampler) {
    std::string png = two_by_two_png();
    return quad_gltf(
        R"(, "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 1, 1, 1],
 "metallicFactor": 0, "baseColorTexture": )" +
            texture_info + R"(}}],
"textures": [{"source": 0, "sampler": 0}], "samplers": [)" +
            sampler + R"(],
"images": [{"uri": ")" +
            png + "\"}]",
        ", \"material\": 0");
}

Color base_color_at(const std::string& gltf, double s, double t) {
    std::string path = write_temp("tex.gltf", gltf);
    auto scene = test::scene_from(
        "version: 1\ncamera: {position: [0,0,1], look_at: [0,0,0]}\n"
        "objects: [{type: mesh, file: " +
        path + "}]\n");
    const auto* mesh = dynamic_cast<const TriangleMesh*>(scene->shapes().at(0));
    const Material* m = mesh->material_of(0);
    IsectPoint isect;
    isect.uv = {s, 1 - t};  // a glTF mesh's v is stored flipped
    isect.normal = isect.geometric_normal = Normal3(0, 0, 1);
    Bsdf bsdf = make_bsdf(*m, isect, MaterialContext{});
    return bsdf.diffuse_albedo();
}

// The quad of quad_gltf with normals and, unless `values` is empty, the attribute `name`
// of `type` (VEC4 ...) holding `values` for the four vertices; `extra_top` and
// `prim_extra` as quad_gltf's.
std::string quad_with(const std::string& name, const char* type,
                      const std::vector<float>& values, const std::string& extra_top = "",
                      const std::string& prim_extra = "") {
    Bytes buf;
    size_t pos = buf.put<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    size_t uv = buf.put<float>({0, 1, 1, 1, 1, 0, 0, 0});
    size_t nrm = buf.put<float>({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
    size_t idx = buf.put<uint16_t>({0, 1, 2, 0, 2, 3});
    size_t extra = buf.b.size();
    for (float v : values) buf.put<float>({v});
    std::ostringstream s;
    s << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
"nodes": [{"mesh": 0}],
"meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "NORMAL": 2)"
      << (values.empty() ? "" : ", \"" + name + "\": 4") << R"(}, "indices": 3)"
      << prim_extra << R"(}]}],
"accessors": [
 {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
 {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
 {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC3"},
 {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"},
 {"bufferView": 4, "componentType": 5126, "count": 4, "type": ")"
      << type << R"("}],
"bufferViews": [
 {"buffer": 0, "byteOffset": )"
      << pos << R"(, "byteLength": 48}, {"buffer": 0, "byteOffset": )" << uv
      << R"(, "byteLength": 32}, {"buffer": 0, "byteOffset": )" << nrm
      << R"(, "byteLength": 48}, {"buffer": 0, "byteOffset": )" << idx
      << R"(, "byteLength": 12}, {"buffer": 0, "byteOffset": )" << extra
      << R"(, "byteLength": )" << std::max<size_t>(4, 4 * values.size()) << R"(}],
"buffers": [{"byteLength": )"
      << buf.b.size() << R"(, "uri": ")" << buf.uri() << "\"}]" << extra_top << "}";
    return s.str();
}

// The hit at (x, y) on the quad of the glTF text `gltf`, written to `file`: its scene
// (which owns the hit's material) and the hit.
struct QuadHit {
    std::unique_ptr<Scene> scene;
    IsectPoint isect;
};
QuadHit hit_quad(const std::string& file, const std::string& gltf, double x, double y) {
    QuadHit q;
    q.scene = test::scene_from(
        "version: 1\ncamera: {position: [0,0,1], look_at: [0,0,0]}\n"
        "objects: [{type: mesh, file: " +
        write_temp(file, gltf) + "}]\n");
    const Shape* mesh = q.scene->shapes().at(0);
    Ray ray(Point3(x, y, 1), Vector3(0, 0, -1));
    ShapeHit hit;
    for (uint32_t prim = 0; prim < 2; ++prim)
        if (mesh->intersect(ray, prim, 0, kInfinity, &hit)) {
            mesh->fill(ray, hit, &q.isect);
            return q;
        }
    ADD_FAILURE() << "the ray missed the quad";
    return q;
}

// The quad with a TANGENT of (tx, ty, tz, w) at every vertex ("" for none): the frame at
// a point inside it.
IsectPoint quad_frame(const std::string& tangent) {
    std::vector<float> t, values;
    std::istringstream in(tangent);
    for (float v; in >> v;) t.push_back(v);
    for (int k = 0; k < 4 && !t.empty(); ++k)
        values.insert(values.end(), t.begin(), t.end());
    return hit_quad("tangents.gltf", quad_with("TANGENT", "VEC4", values), 0.4, 0.6)
        .isect;
}

TEST(Gltf, VertexColoursMultiplyTheBaseColour) {
    // Red at the vertices of x = 0, blue at those of x = 1, times a base colour of 0.5:
    // half way across, half of each, halved.
    QuadHit q = hit_quad(
        "colours.gltf",
        quad_with(
            "COLOR_0", "VEC3", {1, 0, 0, 0, 0, 1, 0, 0, 1, 1, 0, 0},
            R"(, "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0}}])",
            ", \"material\": 0"),
        0.5, 0.3);
    ASSERT_NE(q.isect.material, nullptr);
    const IsectPoint& isect = q.isect;
    Color albedo = make_bsdf(*isect.material, isect, MaterialContext{}).diffuse_albedo();
    EXPECT_NEAR(albedo.r, 0.25, 1e-6);
    EXPECT_NEAR(albedo.g, 0, 1e-6);
    EXPECT_NEAR(albedo.b, 0.25, 1e-6);
}

TEST(Gltf, TangentsOrientTheNormalMapsFrame) {
    // Without TANGENT: the uvs' own frame, dp/du along +x and dp/dv (snell's v, glTF's
    // flipped) along +y.
    IsectPoint plain = quad_frame("");
    EXPECT_NEAR(plain.dpdu.x, 1, 1e-9);
    EXPECT_NEAR(plain.dpdv.y, 1, 1e-9);
    // A tangent along +y (w = 1): dp/du turns to it, keeping its length, and dp/dv to
    // cross(n, t) = -x.
    IsectPoint turned = quad_frame("0 1 0 1");
    EXPECT_NEAR(turned.dpdu.y, 1, 1e-6);
    EXPECT_NEAR(turned.dpdu.x, 0, 1e-6);
    EXPECT_NEAR(turned.dpdv.x, -1, 1e-6);
    // w = -1: the bitangent on the other side.
    IsectPoint mirrored = quad_frame("1 0 0 -1");
    EXPECT_NEAR(mirrored.dpdu.x, 1, 1e-6);
    EXPECT_NEAR(mirrored.dpdv.y, -1, 1e-6);
    // A tangent not perpendicular to the normal is made so.
    IsectPoint tilted = quad_frame("1 0 1 1");
    EXPECT_NEAR(tilted.dpdu.z, 0, 1e-6);
    EXPECT_NEAR(tilted.dpdu.x, 1, 1e-6);
}

// A material whose textures name TEXCOORD_1 gives its primitives that set's uv.
TEST(Gltf, TexturesOnTheSecondUvSetReadIt) {
    two_by_two_png();
    auto material = [](const std::string& info) {
        return R"(, "materials": [{"pbrMetallicRoughness": {"baseColorTexture": )" +
               info +
               R"(}}], "textures": [{"source": 0}], "images": [{"uri": "texels.png"}])";
    };
    // TEXCOORD_1 is TEXCOORD_0 turned half a turn: (1 - u, 1 - v).
    const std::vector<float> turned = {1, 0, 0, 0, 0, 1, 1, 1};
    QuadHit a = hit_quad(
        "a.gltf",
        quad_with("TEXCOORD_1", "VEC2", turned,
                  material(R"({"index": 0, "texCoord": 1})"), R"(, "material": 0)"),
        0.25, 0.4);
    EXPECT_TRUE(a.scene->warnings.empty()) << a.scene->warnings.front();
    QuadHit b = hit_quad("b.gltf",
                         quad_with("TEXCOORD_1", "VEC2", turned,
                                   material(R"({"index": 0})"), R"(, "material": 0)"),
                         0.25, 0.4);
    // Set 0 there, and set 1 half a turn from it.
    EXPECT_GT(std::abs(b.isect.uv.x - 0.5) + std::abs(b.isect.uv.y - 0.5), 0.1);
    EXPECT_NEAR(a.isect.uv.x, 1 - b.isect.uv.x, 1e-9);
    EXPECT_NEAR(a.isect.uv.y, 1 - b.isect.uv.y, 1e-9);
    // A set the primitive lacks: set 0, with a warning.
    auto warnings = [](const QuadHit& q) {
        std::string all;
        for (const std::string& w : q.scene->warnings) all += w + "\n";
        return all;
    };
    QuadHit c = hit_quad(
        "c.gltf",
        quad_with("TEXCOORD_1", "VEC2", {}, material(R"({"index": 0, "texCoord": 1})"),
                  R"(, "material": 0)"),
        0.25, 0.4);
    EXPECT_NEAR(c.isect.uv.x, b.isect.uv.x, 1e-9);
    EXPECT_NEAR(c.isect.uv.y, b.isect.uv.y, 1e-9);
    EXPECT_NE(warnings(c).find("TEXCOORD_1, which it does not have"), std::string::npos)
        << warnings(c);
    // A texCoord past int's range is warned about and read as 0.
    QuadHit e = hit_quad(
        "e.gltf",
        quad_with("TEXCOORD_1", "VEC2", turned,
                  material(R"({"index": 0, "extensions": {"KHR_texture_transform": )"
                           R"({"texCoord": 1e30}}})"),
                  R"(, "material": 0)"),
        0.25, 0.4);
    EXPECT_NEAR(e.isect.uv.x, b.isect.uv.x, 1e-9);
    EXPECT_NE(warnings(e).find("a texCoord outside 0 to 31"), std::string::npos)
        << warnings(e);
    // Two sets in one material: the first texture's, with a warning.
    QuadHit d = hit_quad(
        "d.gltf",
        quad_with("TEXCOORD_1", "VEC2", turned,
                  R"(, "materials": [{"pbrMetallicRoughness": {"baseColorTexture": )"
                  R"({"index": 0, "texCoord": 1}}, "normalTexture": {"index": 0}}],)"
                  R"( "textures": [{"source": 0}], "images": [{"uri": "texels.png"}])",
                  R"(, "material": 0)"),
        0.25, 0.4);
    EXPECT_NEAR(d.isect.uv.x, a.isect.uv.x, 1e-9);
    EXPECT_NE(warnings(d).find("more than one texture coordinate set"), std::string::npos)
        << warnings(d);
}

TEST(Gltf, BaseColourIsTheFactorTimesTheSrgbTexelAtGltfsUv) {
    // t = 0 is the image's top row: texel centres at s, t = 0.25 or 0.75.
    std::string g = textured("{\"index\": 0}", "{}");
    Color red = base_color_at(g, 0.25, 0.25), white = base_color_at(g, 0.75, 0.75);
    EXPECT_NEAR(red.r, 0.5, 1e-3);  // factor 0.5 on red
    EXPECT_NEAR(red.g, 0, 1e-3);
    EXPECT_NEAR(white.r, 0.5, 1e-3);
    EXPECT_NEAR(white.g, 1, 1e-3);
    Color blue = base_color_at(g, 0.25, 0.75);
    EXPECT_NEAR(blue.b, 1, 1e-3);
    EXPECT_NEAR(blue.r, 0, 1e-3);
}

TEST(Gltf, TextureTransformAndWrapModesMoveTheLookup) {
    // offset [0.5, 0]: (0.25, 0.25) reads the texel at (0.75, 0.25), green.
    std::string g = textured(
        R"({"index": 0, "extensions": {"KHR_texture_transform": {"offset": [0.5, 0]}}})",
        "{}");
    EXPECT_NEAR(base_color_at(g, 0.25, 0.25).g, 1, 1e-3);
    // Clamp to edge: s = 1.75 reads the right column, where repeat reads the left.
    std::string c = textured("{\"index\": 0}", "{\"wrapS\": 33071}");
    EXPECT_NEAR(base_color_at(c, 1.75, 0.25).g, 1, 1e-3);
    std::string r = textured("{\"index\": 0}", "{}");
    EXPECT_NEAR(base_color_at(r, 1.25, 0.25).r, 0.5, 1e-3);
    // Mirrored repeat: s = 1.25 reads the mirror image, the right column (green).
    std::string m = textured("{\"index\": 0}", "{\"wrapS\": 33648}");
    EXPECT_NEAR(base_color_at(m, 1.25, 0.25).g, 1, 1e-3);
}

TEST(Gltf, TransmissionIorAndVolumeMakeAnAbsorbingDielectric) {
    std::string g =
        quad_gltf(R"(, "materials": [{"pbrMetallicRoughness": {"metallicFactor": 0},
 "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
  "KHR_materials_ior": {"ior": 1.33},
  "KHR_materials_volume": {"thicknessFactor": 1, "attenuationDistance": 2,
                           "attenuationColor": [0.5, 1, 0.25]}}}])",
                  ", \"material\": 0");
    std::string path = write_temp("volume.gltf", g);
    auto scene = test::scene_from(
        "version: 1\ncamera: {position: [0,0,1], look_at: [0,0,0]}\n"
        "objects: [{type: mesh, file: " +
        path + "}]\n");
    const auto* mesh = dynamic_cast<const TriangleMesh*>(scene->shapes().at(0));
    const Material* m = mesh->material_of(0);
    EXPECT_DOUBLE_EQ(m->interior_ior(), 1.33);
    Color a = m->interior_absorption();
    EXPECT_NEAR(a.r, std::log(2.0) / 2, 1e-12);
    EXPECT_NEAR(a.g, 0, 1e-12);
    EXPECT_NEAR(a.b, std::log(4.0) / 2, 1e-12);
}

// KHR_materials_specular and _clearcoat reach the BSDF: a specular factor of 0 leaves
// the Lambertian base (the whole hemisphere reflects base_color / pi); a coloured F0
// tints the highlight; a coat adds a reflection that is there over a black base.
TEST(Gltf, SpecularAndClearcoatExtensionsShapeTheBsdf) {
    auto bsdf_of = [&](const std::string& material) {
        std::string path = write_temp(
            "ext.gltf",
            quad_gltf(", \"materials\": [" + material + "]", ", \"material\": 0"));
        auto scene = test::scene_from(
            "version: 1\ncamera: {position: [0,0,1], look_at: [0,0,0]}\n"
            "objects: [{type: mesh, file: " +
            path + "}]\n");
        const auto* mesh = dynamic_cast<const TriangleMesh*>(scene->shapes().at(0));
        IsectPoint isect;
        isect.normal = isect.geometric_normal = Normal3(0, 0, 1);
        return make_bsdf(*mesh->material_of(0), isect, MaterialContext{});
    };
    Vector3 wo = normalize(Vector3(0.3, 0.1, 1)), wi = normalize(Vector3(-0.3, -0.1, 1));
    Bsdf diffuse =
        bsdf_of(R"({"pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.4, 0.2, 1],
 "metallicFactor": 0, "roughnessFactor": 0.3},
 "extensions": {"KHR_materials_specular": {"specularFactor": 0}}})");
    Color f = diffuse.f(wo, wi);
    EXPECT_NEAR(f.r, 0.6 / kPi, 1e-12);
    EXPECT_NEAR(f.b, 0.2 / kPi, 1e-12);
    // A black base with a red F0 and a strong index: the mirror-like pair reflects red.
    Bsdf red = bsdf_of(R"({"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1],
 "metallicFactor": 0, "roughnessFactor": 0.3},
 "extensions": {"KHR_materials_specular": {"specularColorFactor": [1, 0.1, 0.1]},
                "KHR_materials_ior": {"ior": 2}}})");
    Color h = red.f(wo, wi);
    EXPECT_NEAR(h.g / h.r, 0.1, 1e-4);  // F0 = 1/9 and 1/90, v.h = 0.95
    Bsdf plain = bsdf_of(R"({"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1],
 "metallicFactor": 0, "roughnessFactor": 1},
 "extensions": {"KHR_materials_specular": {"specularFactor": 0}}})");
    Bsdf coated = bsdf_of(R"({"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1],
 "metallicFactor": 0, "roughnessFactor": 1},
 "extensions": {"KHR_materials_specular": {"specularFactor": 0},
                "KHR_materials_clearcoat": {"clearcoatFactor": 1,
                                            "clearcoatRoughnessFactor": 0.3}}})");
    EXPECT_EQ(plain.f(wo, wi).g, 0);
    EXPECT_GT(coated.f(wo, wi).g, 0.1);
    EXPECT_TRUE(coated.has_non_specular());
}

// scenes/cornell.gltf is scenes/cornell.yaml as glTF (scripts/make-cornell-gltf.py):
// its diffuse walls are metallic-roughness materials with KHR_materials_specular's
// factor 0, its light an emissive material (so no sky is added), its camera a node
// turned about +y. The positions are float32, so a few edge samples may land on the
// other side of an edge; every other sample is the same.
TEST(Gltf, TheCornellBoxRendersAsItsYamlTwin) {
    Image img[2];
    int k = 0;
    for (const char* f : {"/scenes/cornell.yaml", "/scenes/cornell.gltf"}) {
        auto scene = load_scene_file(test::source_dir() + f);
        EXPECT_EQ(scene->lights.size(), 0u) << f;  // the luminaire is an emitting mesh
        scene->options.width = scene->options.height = 32;
        scene->options.samples = 4;
        img[k++] = test::render_scene(*scene);
    }
    int differ = 0;
    Color sum[2];
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            Color a = img[0].at(x, y), b = img[1].at(x, y);
            sum[0] += a, sum[1] += b;
            for (int c = 0; c < 3; ++c)
                differ += std::abs(a[c] - b[c]) > 1e-6 * (1 + a[c]);
        }
    EXPECT_LT(differ, 3 * 32 * 32 / 50) << "more than 2% of the values differ";
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[1][c] / sum[0][c], 1, 2e-3);
}

// A w x h RGBA PNG (8 bits, no filter) of white texels with the alphas given row by row.
std::string rgba_png(int w, int h, const std::vector<unsigned char>& alpha) {
    std::string raw;
    for (int y = 0; y < h; ++y) {
        raw += '\0';
        for (int x = 0; x < w; ++x)
            raw += std::string("\xff\xff\xff") + char(alpha[y * w + x]);
    }
    std::vector<unsigned char> z(compressBound(raw.size()));
    uLongf zn = z.size();
    compress(z.data(), &zn, reinterpret_cast<const Bytef*>(raw.data()), raw.size());
    auto be32 = [](uint32_t v) {
        return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    };
    auto chunk = [&](const std::string& type, const std::string& data) {
        std::string td = type + data;
        uint32_t crc = crc32(0, reinterpret_cast<const Bytef*>(td.data()), td.size());
        return be32(uint32_t(data.size())) + td + be32(crc);
    };
    std::string ihdr = be32(w) + be32(h) + std::string("\x08\x06\x00\x00\x00", 5);
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) +
           chunk("IDAT", std::string(reinterpret_cast<char*>(z.data()), zn)) +
           chunk("IEND", "");
}

// alphaMode MASK cuts the quad where the base colour texture's alpha (times the
// factor's) is below alphaCutoff; BLEND keeps hits with probability alpha (a factor of
// 0: none); OPAQUE ignores alpha.
TEST(Gltf, AlphaModesCutTheSurface) {
    std::ofstream(test::temp_dir() + "/alpha.png", std::ios::binary)
        << rgba_png(2, 2, {255, 0, 0, 255});
    // A scene of the glTF text, prepared for rays.
    auto prepared = [&](const std::string& file, const std::string& gltf) {
        auto scene = test::scene_from(
            "version: 1\ncamera: {position: [0.5,0.5,3], look_at: [0.5,0.5,0]}\n"
            "objects: [{type: mesh, file: " +
            write_temp(file, gltf) + "}]\n");
        EXPECT_TRUE(scene->prepare());
        return scene;
    };
    auto scene_of = [&](const std::string& material) {
        return prepared("alpha.gltf",
                        quad_gltf(", \"materials\": [" + material +
                                      "], \"textures\": [{\"source\": 0}], \"images\": "
                                      "[{\"uri\": \"alpha.png\"}]",
                                  ", \"material\": 0"));
    };
    auto hits = [&](const Scene& s, double x, double y) {
        ShapeHit h;
        return s.intersect(Ray(Point3(x, y, 1), Vector3(0, 0, -1)), 0, kInfinity, &h);
    };
    auto mask = scene_of(R"({"alphaMode": "MASK", "alphaCutoff": 0.5,
 "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})");
    // The image's top row (glTF's t = 0) is at the quad's y = 1: texel (0, 0) is
    // opaque at (0.25, 0.75), texel (1, 0) clear at (0.75, 0.75).
    EXPECT_TRUE(hits(*mask, 0.25, 0.75));
    EXPECT_FALSE(hits(*mask, 0.75, 0.75));
    EXPECT_FALSE(hits(*mask, 0.25, 0.25));
    EXPECT_TRUE(hits(*mask, 0.75, 0.25));
    auto opaque =
        scene_of(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})");
    EXPECT_TRUE(hits(*opaque, 0.75, 0.75));
    auto clear = scene_of(R"({"alphaMode": "BLEND",
 "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0]}})");
    EXPECT_FALSE(hits(*clear, 0.25, 0.75));
    // COLOR_0's alpha multiplies the base colour's: opaque at the vertices of x = 0,
    // clear at those of x = 1, so a cutoff of 0.5 cuts the quad at x = 0.5.
    const std::vector<float> rgba = {1, 1, 1, 1, 1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 1};
    auto vertex = prepared(
        "vertex-alpha.gltf",
        quad_with("COLOR_0", "VEC4", rgba,
                  R"(, "materials": [{"alphaMode": "MASK", "alphaCutoff": 0.5}])",
                  ", \"material\": 0"));
    for (double y : {0.2, 0.8}) {
        EXPECT_TRUE(hits(*vertex, 0.4, y)) << y;
        EXPECT_FALSE(hits(*vertex, 0.6, y)) << y;
    }
    // With OPAQUE the alpha is not used.
    auto opaque_vertex = prepared(
        "vertex-opaque.gltf", quad_with("COLOR_0", "VEC4", rgba, R"(, "materials": [{}])",
                                        ", \"material\": 0"));
    EXPECT_TRUE(hits(*opaque_vertex, 0.6, 0.5));
}

TEST(Gltf, CamerasAndLightsBecomeTheScenes) {
    // Cameras.gltf: a perspective camera (yfov 0.7, aspect 1) at [0.5, 0.5, 3.0], and an
    // orthographic one (xmag = ymag = 1) at the same place.
    auto scene = load_scene_file(data("Cameras.gltf"));
    const CameraDesc& c = scene->camera_desc;
    EXPECT_NEAR(c.position.x, 0.5, 1e-9);
    EXPECT_NEAR(c.position.z, 3.0, 1e-9);
    EXPECT_NEAR(c.fov, 0.7 * 180 / kPi, 1e-9);  // aspect 1: horizontal = vertical
    EXPECT_FALSE(c.orthographic);
    EXPECT_EQ(scene->options.width, scene->options.height);
    // No lights in the file: a white sky, and a warning saying so.
    EXPECT_EQ(scene->lights.size(), 1u);
    EXPECT_FALSE(scene->warnings.empty());
    GltfAsset a = read_gltf(data("Cameras.gltf"), "c.gltf");
    ASSERT_EQ(a.cameras.size(), 2u);
    auto ortho = load_scene_file(data("Cameras.gltf"), LoadOptions{a.cameras[1].name});
    EXPECT_TRUE(ortho->camera_desc.orthographic);
    EXPECT_NEAR(ortho->camera_desc.view_width, 2, 1e-9);
    try {
        load_scene_file(data("Cameras.gltf"), LoadOptions{"nope"});
        ADD_FAILURE() << "a camera that is not there loaded";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("no camera named 'nope'"),
                  std::string::npos);
    }
}

TEST(Gltf, PunctualLightsKeepTheirIntensityAndCone) {
    std::string lights = R"(, "extensionsUsed": ["KHR_lights_punctual"],
"extensions": {"KHR_lights_punctual": {"lights": [
 {"type": "spot", "color": [1, 0.5, 0.25], "intensity": 3,
  "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}}]}})";
    // The light hangs on a second node at [0, 0, 4], looking down its -z.
    std::string g = quad_gltf(lights, "", "");
    auto swap = [&](const std::string& from, const std::string& to) {
        size_t at = g.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        g.replace(at, from.size(), to);
    };
    swap("\"scenes\": [{\"nodes\": [0]}]", "\"scenes\": [{\"nodes\": [0, 1]}]");
    swap("\"nodes\": [{\"mesh\": 0}]",
         "\"nodes\": [{\"mesh\": 0}, {\"translation\": [0, 0, 4], \"extensions\": "
         "{\"KHR_lights_punctual\": {\"light\": 0}}}]");
    auto scene = load_scene_file(write_temp("spot.gltf", g));
    ASSERT_EQ(scene->lights.size(), 1u);
    // pbrt-v4's spot power: 2 pi I (1 - (cos inner + cos outer) / 2).
    double expect = 2 * kPi * 3 * (1 - (std::cos(0.2) + std::cos(0.6)) / 2);
    EXPECT_NEAR(scene->lights[0]->power().r, expect, 1e-9);
    EXPECT_NEAR(scene->lights[0]->power().b, expect / 4, 1e-9);
    // On the axis, 4 below: I / d^2; outside the outer cone, nothing.
    LightSampleContext on{Point3(0, 0, 0), Normal3(0, 0, 1)};
    auto s = scene->lights[0]->sample_li(on, {0.5, 0.5});
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->L.r, 3.0 / 16, 1e-12);
    LightSampleContext off{Point3(4 * std::tan(0.61), 0, 0), Normal3(0, 0, 1)};
    EXPECT_FALSE(scene->lights[0]->sample_li(off, {0.5, 0.5}));
}

TEST(Gltf, ConvertedSceneRendersTheSameImage) {
    std::string path = data("Box.glb");
    auto direct = load_scene_file(path);
    direct->options.width = 40, direct->options.height = 30, direct->options.samples = 4;
    GltfSceneText g = gltf_scene(path, "", "Box.glb");
    auto converted = load_scene_string(g.yaml, "box.yaml", data(""));
    converted->options = direct->options;
    Image a = test::render_scene(*direct), b = test::render_scene(*converted);
    EXPECT_EQ(test::max_difference(a, b), 0);
    double sum = 0;
    for (const Color& c : a.pixels) sum += c.average();
    EXPECT_GT(sum, 0);  // the box is lit and seen
}

TEST(Gltf, MistakesAreErrorsThatNameTheFile) {
    auto error_of = [](const std::string& text, const std::string& name = "bad.gltf") {
        std::string p = write_temp(name, text);
        try {
            read_gltf(p, name);
        } catch (const MeshError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    std::string ok = quad_gltf();
    auto with = [&](const std::string& from, const std::string& to) {
        std::string s = ok;
        size_t at = s.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) s.replace(at, from.size(), to);
        return s;
    };
    // An index past the vertices.
    EXPECT_NE(error_of(with("\"count\": 4, \"type\": \"VEC3\"",
                            "\"count\": 2, \"type\": \"VEC3\""))
                  .find("bad.gltf: "),
              std::string::npos);
    // An accessor longer than its buffer view.
    EXPECT_NE(error_of(with("\"count\": 4, \"type\": \"VEC2\"",
                            "\"count\": 40, \"type\": \"VEC2\""))
                  .find("past the end"),
              std::string::npos);
    // An accessor that does not exist.
    EXPECT_NE(error_of(with("\"indices\": 2", "\"indices\": 7")).find("bad.gltf: "),
              std::string::npos);
    // A node that is its own child.
    EXPECT_NE(error_of(with("{\"mesh\": 0}", "{\"mesh\": 0, \"children\": [0]}"))
                  .find("reached twice"),
              std::string::npos);
    // A required extension snell does not read.
    EXPECT_NE(
        error_of(
            with(
                "\"scene\": 0",
                "\"extensionsRequired\": [\"KHR_draco_mesh_compression\"], \"scene\": 0"))
            .find("KHR_draco"),
        std::string::npos);
    // A missing external buffer, a truncated binary file, and no JSON at all.
    EXPECT_FALSE(error_of(with("data:", "no-such-file-")).empty());
    std::ifstream glb(data("Box.glb"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(glb)),
                      std::istreambuf_iterator<char>());
    EXPECT_FALSE(error_of(bytes.substr(0, bytes.size() / 2), "cut.glb").empty());
    EXPECT_FALSE(error_of("{ \"asset\": ").empty());
    // Through the scene loader: a located error, exit status 2 from the command line.
    std::string p = write_temp("bad.gltf", with("\"indices\": 2", "\"indices\": 7"));
    std::string err = test::load_error(
        "version: 1\ncamera: {position: [0,0,1], look_at: [0,0,0]}\n"
        "objects: [{type: mesh, file: " +
        p + "}]\n");
    EXPECT_NE(err.find("test.yaml:3:"), std::string::npos) << err;
    std::string out;
    EXPECT_EQ(test::run(std::string(SNELL_BINARY) + " render " + p + " -o " +
                            test::temp_dir() + "/x.png --quiet",
                        &out),
              2)
        << out;
}

}  // namespace
}  // namespace snell
