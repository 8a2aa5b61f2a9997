#include "snell/io/gltf_scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "snell/io/gltf_reader.h"
#include "snell/io/scene_error.h"
#include "snell/math/bounds.h"

namespace snell {

namespace {

constexpr double kDegrees = 180 / 3.14159265358979323846;

void emit_vec(YAML::Emitter& e, const char* key, double x, double y, double z) {
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << x << y << z
      << YAML::EndSeq;
}

}  // namespace

GltfSceneText gltf_scene(const std::string& path, const std::string& camera_name,
                         const std::string& mesh_path) {
    GltfAsset a;
    try {
        a = read_gltf(path, path);
    } catch (const MeshError& e) {
        // The reader's message already starts with the file's name.
        std::string m = e.what();
        if (m.rfind(path + ": ", 0) == 0) m = m.substr(path.size() + 2);
        throw SceneError(path, 0, 0, m);
    } catch (const InputError& e) {
        throw SceneError(path, 0, 0, e.what());
    }
    GltfSceneText out;
    for (const std::string& w : a.warnings)
        out.warnings.push_back(path + ": warning: " + w);
    if (a.mesh.indices.empty())
        throw SceneError(path, 0, 0, "the file's scene has no triangles");
    Bounds3 b;
    for (const Point3& p : a.mesh.positions) b.extend(p);

    YAML::Emitter e;
    e.SetDoublePrecision(17);
    e << YAML::BeginMap;
    e << YAML::Key << "version" << YAML::Value << 1;
    // The camera: the named one, the first, or a framing of the bounds.
    const GltfCamera* cam = nullptr;
    if (!camera_name.empty()) {
        for (const GltfCamera& c : a.cameras)
            if (c.name == camera_name) cam = &c;
        if (!cam) {
            std::string names;
            for (const GltfCamera& c : a.cameras)
                names += (names.empty() ? "" : ", ") + c.name;
            throw SceneError(path, 0, 0,
                             "--camera: the file has no camera named '" + camera_name +
                                 "'" +
                                 (names.empty() ? " (it has no cameras)"
                                                : " (its cameras: " + names + ")"));
        }
    } else if (!a.cameras.empty()) {
        cam = &a.cameras.front();
    }
    double aspect = 4.0 / 3.0;
    if (cam && cam->orthographic && cam->ymag > 0 && cam->xmag > 0)
        aspect = cam->xmag / cam->ymag;
    if (cam && !cam->orthographic && cam->aspect > 0) aspect = cam->aspect;
    aspect = std::clamp(aspect, 1.0 / 16, 16.0);
    int height = 720, width = std::max(1, int(std::lround(720 * aspect)));
    e << YAML::Key << "image" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "width" << YAML::Value << width << YAML::Key << "height" << YAML::Value << height
      << YAML::EndMap;
    e << YAML::Key << "camera" << YAML::Value << YAML::Flow << YAML::BeginMap;
    if (cam) {
        Point3 p = cam->position;
        Vector3 f = normalize(cam->forward), up = cam->up;
        emit_vec(e, "position", p.x, p.y, p.z);
        emit_vec(e, "look_at", p.x + f.x, p.y + f.y, p.z + f.z);
        emit_vec(e, "up", up.x, up.y, up.z);
        if (cam->orthographic) {
            e << YAML::Key << "projection" << YAML::Value << "orthographic";
            e << YAML::Key << "view_width" << YAML::Value << 2 * cam->xmag;
        } else {
            double yfov = std::clamp(cam->yfov, 1e-4, 3.1);
            double fov = 2 * std::atan(std::tan(yfov / 2) * aspect) * kDegrees;
            e << YAML::Key << "fov" << YAML::Value << std::min(fov, 179.0);
        }
    } else {
        Point3 c = b.centroid();
        double r = std::max(length(b.diagonal()) / 2, 1e-6);
        double yfov = 45 / kDegrees;
        double d = r / std::sin(yfov / 2) * 1.05;
        emit_vec(e, "position", c.x, c.y, c.z + d);
        emit_vec(e, "look_at", c.x, c.y, c.z);
        e << YAML::Key << "fov" << YAML::Value
          << 2 * std::atan(std::tan(yfov / 2) * aspect) * kDegrees;
        out.warnings.push_back(path + ": warning: the file has no camera: framing its " +
                               "bounds from +z");
    }
    e << YAML::EndMap;
    e << YAML::Key << "render" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "integrator" << YAML::Value << "path" << YAML::Key << "samples" << YAML::Value
      << 64 << YAML::Key << "max_depth" << YAML::Value << 8 << YAML::EndMap;
    // glTF's default material (its specification, 3.9.6): white, metallic 1, roughness 1.
    e << YAML::Key << "materials" << YAML::Value << YAML::BeginMap << YAML::Key
      << "gltf_default" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "type" << YAML::Value << "principled" << YAML::Key << "base_color" << YAML::Value
      << 1 << YAML::Key << "metallic" << YAML::Value << 1 << YAML::Key << "roughness"
      << YAML::Value << 1 << YAML::EndMap << YAML::EndMap;
    e << YAML::Key << "lights" << YAML::Value << YAML::BeginSeq;
    for (const GltfLight& l : a.lights) {
        e << YAML::Flow << YAML::BeginMap;
        e << YAML::Key << "type" << YAML::Value << l.type;
        Vector3 d = normalize(l.direction);
        if (l.type != "directional")
            emit_vec(e, "position", l.position.x, l.position.y, l.position.z);
        if (l.type != "point") emit_vec(e, "direction", d.x, d.y, d.z);
        if (l.type == "spot") {
            double outer = std::clamp(l.outer_cone, 1e-4, 3.14159265358979323846 / 2);
            double inner = std::clamp(l.inner_cone, 0.0, outer);
            e << YAML::Key << "angle" << YAML::Value << outer * kDegrees;
            e << YAML::Key << "inner_angle" << YAML::Value << inner * kDegrees;
        }
        emit_vec(e, "color", std::max(l.color.r, 0.0), std::max(l.color.g, 0.0),
                 std::max(l.color.b, 0.0));
        e << YAML::Key << "intensity" << YAML::Value << l.intensity;
        e << YAML::EndMap;
    }
    // A file that lights itself (punctual lights or an emissive material a primitive
    // uses) is rendered as it is; one with neither under a sky, as viewers show it.
    bool emits = false;
    for (const GltfAsset::Slot& slot : a.slots)
        if (slot.material >= 0 && !(a.materials[slot.material].emissive *
                                    a.materials[slot.material].emissive_strength)
                                       .is_black())
            emits = true;
    if (a.lights.empty() && !emits) {
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value
          << "environment" << YAML::Key << "color" << YAML::Value << 1 << YAML::EndMap;
        out.warnings.push_back(path + ": warning: the file has no lights: lit by a " +
                               "uniform white sky (radiance 1)");
    }
    e << YAML::EndSeq;
    e << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
    e << YAML::BeginMap << YAML::Key << "type" << YAML::Value << "group" << YAML::Key
      << "material" << YAML::Value << "gltf_default" << YAML::Key << "children"
      << YAML::Value << YAML::BeginSeq << YAML::Flow << YAML::BeginMap << YAML::Key
      << "type" << YAML::Value << "mesh" << YAML::Key << "file" << YAML::Value
      << mesh_path << YAML::EndMap << YAML::EndSeq << YAML::EndMap;
    e << YAML::EndSeq;
    e << YAML::EndMap;
    out.yaml = std::string(e.c_str()) + "\n";
    return out;
}

}  // namespace snell
