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
// Names of the object types (`type:` of an object), in the order the docs list them.
std::vector<std::string> object_type_names();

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

    // What building one object knows, for its type's factory: its checked parameters,
    // where they came from, its frame and material, and the medium inside it (which
    // the factory may place itself, clearing it).
    struct ObjectContext {
        const Source& src;
        Params& q;
        const std::string& type;
        const Transform& xf;
        const Material* mat;
        const Medium*& interior;
        const YAML::Node& interior_node;
        int depth;
    };
    // An object type: its name, the factory that builds it (which returns no shape
    // when it added its own, as a mesh does), and whether it is a surface of its own
    // that a material's alpha cuts out.
    struct ObjectType {
        const char* name;
        std::unique_ptr<Shape> (ObjectBuilder::*create)(ObjectContext&);
        bool surface;
    };
    static const std::vector<ObjectType>& object_types();
    static const ObjectType* find_object_type(const std::string& name);

    // What building one material knows, for its type's factory: its checked
    // parameters, their file, its type, and the Whitted integrator's reading of it,
    // which the factory fills for every type but the chapter's own.
    struct MaterialBuild {
        const Source& src;
        Params& p;
        const std::string& type;
        ChapterModel& chapter;
    };
    struct MaterialType {
        const char* name;
        std::shared_ptr<Material> (ObjectBuilder::*create)(MaterialBuild&);
    };
    static const std::vector<MaterialType>& material_types();
    static const MaterialType* find_material_type(const std::string& name);

  private:
    // The factories of the object types (object_types() names them).
    std::unique_ptr<Shape> create_sphere(ObjectContext& ctx);
    std::unique_ptr<Shape> create_plane(ObjectContext& ctx);
    std::unique_ptr<Shape> create_box(ObjectContext& ctx);
    std::unique_ptr<Shape> create_rectangle(ObjectContext& ctx);
    std::unique_ptr<Shape> create_disk(ObjectContext& ctx);
    std::unique_ptr<Shape> create_quadric_of_revolution(ObjectContext& ctx);
    std::unique_ptr<Shape> create_torus(ObjectContext& ctx);
    std::unique_ptr<Shape> create_blob(ObjectContext& ctx);
    std::unique_ptr<Shape> create_julia(ObjectContext& ctx);
    std::unique_ptr<Shape> create_mandelbulb(ObjectContext& ctx);
    std::unique_ptr<Shape> create_bezier_patches(ObjectContext& ctx);
    std::unique_ptr<Shape> create_mesh(ObjectContext& ctx);  // adds the mesh itself
    std::unique_ptr<Shape> create_group(ObjectContext& ctx);
    std::unique_ptr<Shape> create_csg(ObjectContext& ctx);
    std::unique_ptr<Shape> create_instance(ObjectContext& ctx);
    // The factories of the material types (material_types() names them;
    // material_builder.cpp).
    std::shared_ptr<Material> create_phong(MaterialBuild& mb);
    std::shared_ptr<Material> create_diffuse(MaterialBuild& mb);
    std::shared_ptr<Material> create_diffuse_transmission(MaterialBuild& mb);
    std::shared_ptr<Material> create_conductor(MaterialBuild& mb);
    std::shared_ptr<Material> create_dielectric(MaterialBuild& mb);
    std::shared_ptr<Material> create_interface(MaterialBuild& mb);
    std::shared_ptr<Material> create_measured(MaterialBuild& mb);
    std::shared_ptr<Material> create_plastic(MaterialBuild& mb);
    std::shared_ptr<Material> create_coated(MaterialBuild& mb);
    std::shared_ptr<Material> create_mix(MaterialBuild& mb);
    std::shared_ptr<Material> create_principled(MaterialBuild& mb);
    FloatTexture roughness_pair(Params& p, double def, FloatTexture* u, FloatTexture* v);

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
