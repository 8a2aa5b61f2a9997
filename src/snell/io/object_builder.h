// Builds materials, textures and objects from scene descriptions: named materials and
// definitions, groups (transforms compose, materials inherit), instances, meshes.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "snell/io/mesh_io.h"
#include "snell/io/params.h"
#include "snell/scene/instance.h"
#include "snell/scene/scene.h"
#include "snell/shading/dispersion.h"

namespace snell {

// Names of the material types, for messages and the command line.
const std::vector<std::string>& material_type_names();

// The chapter's reading of a principled material (for `whitted`), from `c` (the
// defaults): base colour, mean metallic, transmission and roughness, and ior.
ChapterModel principled_chapter_model(ChapterModel c, const TexturePtr& base, double mt,
                                      double tr, double a, double ior);

struct GltfAsset;

class ObjectBuilder {
  public:
    explicit ObjectBuilder(Scene* scene) : scene_(scene) {}

    // Records the entries of a `materials:` or `definitions:` mapping (later files win).
    void add_named(const Source& src, const YAML::Node& map, bool definitions);
    // Builds every named material (so that an unused one with an error is reported too).
    void build_materials();
    // Counts the object nodes a top-level object expands to, before any is built: more
    // than kMaxObjects in all is an error at the object that passes the limit.
    void count(const Source& src, const YAML::Node& node);
    // Builds one top-level object (and its children) into the scene.
    void build(const Source& src, const YAML::Node& node);

    // A `transform:` list (as objects take it; environment lights read one too).
    Transform read_transform(const Source& src, const YAML::Node& node);

  private:
    struct Named {
        Source src;
        YAML::Node key, value;
    };
    static std::vector<std::string> keys_of_named(const std::map<std::string, Named>& m) {
        std::vector<std::string> k;
        for (const auto& [name, v] : m) k.push_back(name);
        return k;
    }
    void build_object(const Source& src, const YAML::Node& node, const Transform& parent,
                      const Material* inherited, int depth);
    // The object nodes `node` expands to, counting each use of an alias (saturating
    // past the limit).
    uint64_t expanded_size(const Source& src, const YAML::Node& node, int depth);
    // --- materials (material_builder.cpp) ---
    const Material* material(const Source& src, const YAML::Node& node);
    // The shared `interface` material of media boundaries without a surface.
    const Material* interface_material();
    // The named material, built on first use (a mix may name one defined after it).
    const Material* named_material(const Source& src, const YAML::Node& where,
                                   const std::string& name);
    std::shared_ptr<Material> read_material(const Source& src, const YAML::Node& node,
                                            const std::string& name);
    TexturePtr read_texture(const Source& src, const YAML::Node& node,
                            const std::string& what, bool allow_texture,
                            bool srgb = true);
    TexturePtr color_texture(Params& p, const std::string& key, const Color& def);
    FloatTexture float_texture(Params& p, const std::string& key, double def);
    double index_of_refraction(Params& p, double def);
    // A dielectric's `ior`: a number, a named glass, {sellmeier: [B1,B2,B3,C1,C2,C3]} or
    // {cauchy: [A, B]}; the index at the d line, and the dispersion if it has one.
    double dielectric_ior(Params& p, double def, std::optional<Dispersion>* dispersion);
    std::shared_ptr<const Image> load_image(const Source& src, const YAML::Node& where,
                                            const std::string& file, bool srgb,
                                            double gamma = 0);
    void build_moving(Params& q, const Transform& parent, const Material* inherited,
                      int depth);
    void build_mesh(Params& p, const Transform& xf, const Material* mat,
                    bool explicit_material);
    // The materials of a glTF file's slots into mesh->materials (null where a primitive
    // names none: the object's own material); its warnings into the scene's.
    void gltf_materials(const Source& src, const YAML::Node& where,
                        const GltfAsset& asset, MeshData* mesh);
    // Adds a located warning to the scene's, once.
    void warn_at(const Source& src, const YAML::Node& where, const std::string& msg);
    void mtl_materials(const Source& src, const YAML::Node& where, const std::string& dir,
                       const std::vector<MtlMaterial>& mtls, const Material* inherited,
                       MeshData* mesh);
    // Adds a built shape to the list being filled: the scene's, or a prototype's.
    void add(std::unique_ptr<Shape> shape);
    BoundsKind read_bounds(Params& q, const std::string& def);

    Scene* scene_;
    uint64_t objects_counted_ = 0;  // object nodes the top-level objects expand to
    std::map<std::pair<std::string, int>, uint64_t> expanded_sizes_;
    std::map<std::string, Named> material_nodes_, definition_nodes_;
    std::map<std::string, std::shared_ptr<Material>> materials_;
    const Material* interface_ = nullptr;
    const Medium* mesh_interior_ = nullptr;  // the medium of the mesh being built
    Shape* last_mesh_ = nullptr;             // the mesh build_mesh added last
    std::map<std::string, std::shared_ptr<const Image>> images_;
    std::vector<std::string> materials_open_;                // mix loop detection
    std::vector<std::string> definitions_open_;              // instance loop detection
    std::vector<std::unique_ptr<Shape>>* target_ = nullptr;  // null: the scene itself
    bool in_csg_ = false;                                    // building a CSG child
    int instance_depth_ = 0;  // prototypes enclosing the object being built
    // A moving object is built twice: as the moving instance, then itself, in its own
    // frame, inside it; this is the node of the second build.
    const YAML::Node* moving_node_ = nullptr;
    std::map<std::pair<std::string, const Material*>, std::shared_ptr<Prototype>>
        prototypes_;
};

}  // namespace snell
