// Wavefront OBJ through tinyobjloader; MTL materials (Kd and map_Kd, Ks and Ns, Ke and
// map_Ke, d and map_d, Tf, Ni, illum, bump, norm) become per-face materials.
#include <tiny_obj_loader.h>

#include <filesystem>
#include <map>

#include "snell/io/mesh_io.h"

namespace snell {

MeshData read_obj(const std::string& path, const std::string& name,
                  std::vector<MtlMaterial>* materials) {
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;  // fan triangulation
    config.vertex_color = false;
    config.mtl_search_path = std::filesystem::path(path).parent_path().string();
    tinyobj::ObjReader reader;
    if (!std::filesystem::exists(path))
        throw MeshError(name +
                        ": error: cannot open the mesh file: No such file or directory");
    if (!reader.ParseFromFile(path, config)) {
        std::string err = reader.Error();
        while (!err.empty() && err.back() == '\n') err.pop_back();
        throw MeshError(name +
                        ": error: " + (err.empty() ? "cannot read the OBJ file" : err));
    }
    const auto& attrib = reader.GetAttrib();
    const auto& mtls = reader.GetMaterials();
    MeshData mesh;
    // OBJ indexes positions, normals and uvs separately; a vertex is a distinct triple.
    std::map<std::tuple<int, int, int>, uint32_t> vertex_of;
    bool any_normals = !attrib.normals.empty(), any_uvs = !attrib.texcoords.empty();
    std::vector<uint32_t> mtl_index(mtls.size());
    for (size_t i = 0; i < mtls.size(); ++i) {
        MtlMaterial m;
        m.name = mtls[i].name;
        m.kd = Color(mtls[i].diffuse[0], mtls[i].diffuse[1], mtls[i].diffuse[2]);
        auto map = [](const std::string& file, const tinyobj::texture_option_t& o) {
            MtlMap t;
            t.file = file;
            for (int k = 0; k < 2; ++k)
                t.scale[k] = o.scale[k], t.offset[k] = o.origin_offset[k];
            t.clamp = o.clamp;
            t.bump_multiplier = o.bump_multiplier;
            return t;
        };
        const tinyobj::material_t& t = mtls[i];
        m.map_kd = map(t.diffuse_texname, t.diffuse_texopt);
        m.map_ke = map(t.emissive_texname, t.emissive_texopt);
        m.map_d = map(t.alpha_texname, t.alpha_texopt);
        m.norm = map(t.normal_texname, t.normal_texopt);
        for (const auto& [key, file] :
             {std::pair<const char*, const std::string&>{"map_Ka", t.ambient_texname},
              {"bump", t.bump_texname},
              {"map_Ks", t.specular_texname},
              {"map_Ns", t.specular_highlight_texname},
              {"disp", t.displacement_texname},
              {"refl", t.reflection_texname},
              {"map_Pr", t.roughness_texname},
              {"map_Pm", t.metallic_texname},
              {"map_Ps", t.sheen_texname}})
            if (!file.empty()) m.unread_maps.push_back(key);
        m.ke = Color(mtls[i].emission[0], mtls[i].emission[1], mtls[i].emission[2]);
        m.ks = Color(mtls[i].specular[0], mtls[i].specular[1], mtls[i].specular[2]);
        m.ns = mtls[i].shininess;
        m.ni = mtls[i].ior;
        m.d = mtls[i].dissolve;
        m.tf = Color(mtls[i].transmittance[0], mtls[i].transmittance[1],
                     mtls[i].transmittance[2]);
        // tinyobjloader leaves an absent Tf at 0 and an absent illum at 0: read both as
        // not given (a clear filter; the model from Ks).
        if (m.tf.is_black()) m.tf = Color(1);
        m.illum = mtls[i].illum > 0 ? mtls[i].illum : -1;
        mtl_index[i] = static_cast<uint32_t>(materials->size());
        materials->push_back(m);
    }
    bool per_face = !mtls.empty();
    for (const auto& shape : reader.GetShapes()) {
        const auto& m = shape.mesh;
        size_t offset = 0;
        for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
            int nv = m.num_face_vertices[f];
            std::array<uint32_t, 3> tri{};
            for (int k = 0; k < nv && k < 3; ++k) {
                const tinyobj::index_t& idx = m.indices[offset + k];
                auto key = std::make_tuple(idx.vertex_index, idx.normal_index,
                                           idx.texcoord_index);
                auto it = vertex_of.find(key);
                if (it == vertex_of.end()) {
                    if (idx.vertex_index < 0 ||
                        size_t(idx.vertex_index) * 3 + 2 >= attrib.vertices.size())
                        throw MeshError(name + ": error: a face names vertex " +
                                        std::to_string(idx.vertex_index + 1) +
                                        ", but the file has " +
                                        std::to_string(attrib.vertices.size() / 3));
                    uint32_t id = static_cast<uint32_t>(mesh.positions.size());
                    const auto& v = attrib.vertices;
                    size_t vi = size_t(idx.vertex_index) * 3;
                    mesh.positions.emplace_back(v[vi], v[vi + 1], v[vi + 2]);
                    if (idx.normal_index >= 0 &&
                        size_t(idx.normal_index) * 3 + 2 >= attrib.normals.size())
                        throw MeshError(name + ": error: a face names normal " +
                                        std::to_string(idx.normal_index + 1) +
                                        ", but the file has " +
                                        std::to_string(attrib.normals.size() / 3));
                    if (idx.texcoord_index >= 0 &&
                        size_t(idx.texcoord_index) * 2 + 1 >= attrib.texcoords.size())
                        throw MeshError(name +
                                        ": error: a face names texture coordinate " +
                                        std::to_string(idx.texcoord_index + 1) +
                                        ", but the file has " +
                                        std::to_string(attrib.texcoords.size() / 2));
                    if (any_normals) {
                        if (idx.normal_index >= 0) {
                            size_t ni = size_t(idx.normal_index) * 3;
                            mesh.normals.emplace_back(attrib.normals[ni],
                                                      attrib.normals[ni + 1],
                                                      attrib.normals[ni + 2]);
                        } else {
                            mesh.normals.emplace_back(0, 0, 0);  // flat where missing
                        }
                    }
                    if (any_uvs) {
                        if (idx.texcoord_index >= 0) {
                            size_t ti = size_t(idx.texcoord_index) * 2;
                            mesh.uvs.push_back(
                                {attrib.texcoords[ti], attrib.texcoords[ti + 1]});
                        } else {
                            mesh.uvs.push_back({0, 0});
                        }
                    }
                    it = vertex_of.emplace(key, id).first;
                }
                tri[k] = it->second;
            }
            if (nv == 3) {
                mesh.indices.push_back(tri);
                if (per_face) {
                    int mid = f < m.material_ids.size() ? m.material_ids[f] : -1;
                    if (mid < 0 || size_t(mid) >= mtls.size()) {
                        mesh.face_material.push_back(
                            static_cast<uint32_t>(materials->size()));
                    } else {
                        mesh.face_material.push_back(mtl_index[mid]);
                    }
                }
            }
            offset += nv;
        }
    }
    return mesh;
}

}  // namespace snell
