#include "snell/io/object_builder.h"

#include <algorithm>
#include <filesystem>

#include "snell/geometry/bezier_patch.h"
#include "snell/geometry/blob.h"
#include "snell/geometry/box.h"
#include "snell/geometry/csg.h"
#include "snell/geometry/cylinder.h"
#include "snell/geometry/disk.h"
#include "snell/geometry/fractal.h"
#include "snell/geometry/masked_shape.h"
#include "snell/geometry/plane.h"
#include "snell/geometry/rectangle.h"
#include "snell/geometry/sphere.h"
#include "snell/geometry/subdivision.h"
#include "snell/geometry/torus.h"
#include "snell/geometry/triangle_mesh.h"
#include "snell/image/image_io.h"
#include "snell/io/gltf_reader.h"
#include "snell/io/mesh_io.h"
#include "snell/scene/instance.h"
#include "snell/util/memory_limit.h"

namespace snell {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxNesting = 128;
// Object nodes one scene may expand to. YAML aliases repeat their node in full each time
// they are used, so a small file can name an exponential number of objects; instances
// of a definition share one copy and are not counted here.
constexpr uint64_t kMaxObjects = uint64_t(1) << 22;
constexpr uint64_t kBytesPerObject = 1024;

// The azimuth a quadric keeps (pbrt-v4's phimax), `phi_max` in degrees above 0; 360
// (the default) is exactly 2 pi, so a whole quadric stays bit for bit what it was.
Real read_phi_max(Params& q) {
    double deg = q.number_in("phi_max", 360, 0, 360);
    if (!(deg > 0)) q.fail("phi_max", "phi_max must be above 0 degrees");
    return deg >= 360 ? 2 * kPi : radians(deg);
}

template <class T>
std::vector<std::string> keys_of(const std::map<std::string, T>& m) {
    std::vector<std::string> k;
    for (const auto& [name, v] : m) k.push_back(name);
    return k;
}

}  // namespace

void ObjectBuilder::add_named(const Source& src, const YAML::Node& map,
                              bool definitions) {
    const char* what = definitions ? "definitions" : "materials";
    if (!map.IsMap())
        fail_at(
            src, map,
            std::string(what) + ": expected a mapping of names, found " + describe(map));
    for (auto it = map.begin(); it != map.end(); ++it) {
        if (!it->first.IsScalar())
            fail_at(src, it->first, std::string(what) + ": expected a name");
        (definitions ? definition_nodes_ : material_nodes_)[it->first.Scalar()] = {
            src, it->first, it->second};
    }
}

// Entries apply first to last: the first acts on the object first.
Transform ObjectBuilder::read_transform(const Source& src, const YAML::Node& node) {
    if (!node.IsSequence())
        fail_at(src, node,
                "transform: expected a list of steps, found " + describe(node));
    Transform xf;
    for (const YAML::Node& step : node) {
        if (!step.IsMap() || step.size() != 1)
            fail_at(src, step,
                    "transform: each step is a mapping with one key (scale, rotate, "
                    "rotate_x, rotate_y, rotate_z, translate or matrix), found " +
                        describe(step));
        std::string key = step.begin()->first.Scalar();
        YAML::Node v = step.begin()->second;
        Transform t;
        if (key == "scale") {
            Vector3 s = v.IsScalar() ? Vector3(1, 1, 1) * read_number(src, v, "scale")
                                     : read_vector(src, v, "scale");
            if (s.x == 0 || s.y == 0 || s.z == 0)
                fail_at(src, v,
                        "scale: a zero scale flattens the object (degenerate transform)");
            t = Transform::scale(s.x, s.y, s.z);
        } else if (key == "translate") {
            t = Transform::translate(read_vector(src, v, "translate"));
        } else if (key == "rotate") {
            Params p(src, v, "rotate");
            Vector3 axis = p.vector("axis");
            if (!(length(axis) > 0)) p.fail("axis", "the axis is the zero vector");
            t = Transform::rotate(p.number("angle"), axis);
            p.finish();
        } else if (key == "rotate_x" || key == "rotate_y" || key == "rotate_z") {
            Vector3 axis(key == "rotate_x", key == "rotate_y", key == "rotate_z");
            t = Transform::rotate(read_number(src, v, key), axis);
        } else if (key == "matrix") {
            if (!v.IsSequence() || v.size() != 16)
                fail_at(src, v,
                        "matrix: expected 16 numbers (row-major), found " + describe(v));
            Matrix4 m;
            for (int i = 0; i < 16; ++i)
                m.m[i / 4][i % 4] = read_number(src, v[i], "matrix");
            if (m.m[3][0] != 0 || m.m[3][1] != 0 || m.m[3][2] != 0 || m.m[3][3] != 1)
                fail_at(src, v,
                        "matrix: the last row must be [0, 0, 0, 1] (an affine map)");
            auto tm = Transform::from_matrix(m);
            if (!tm)
                fail_at(src, v, "matrix: the matrix is singular (degenerate transform)");
            t = *tm;
        } else {
            fail_at(src, step.begin()->first,
                    "transform: unknown step '" + key + "'" +
                        suggestion(key, {"scale", "rotate", "rotate_x", "rotate_y",
                                         "rotate_z", "translate", "matrix"}));
        }
        xf = t * xf;
    }
    return xf;
}

void ObjectBuilder::count(const Source& src, const YAML::Node& node) {
    // Counted before anything is built: an alias bomb would otherwise take minutes and
    // gigabytes to reach the limit.
    objects_counted_ += expanded_size(src, node, 0);
    if (objects_counted_ > kMaxObjects)
        fail_at(src, node,
                "the scene expands to more than " + std::to_string(kMaxObjects) +
                    " objects (each use of a YAML alias repeats its node in full; to "
                    "repeat an object, make it a definition and use instances)");
    // And what they take: about a kilobyte each (shape, transforms, the accelerator's
    // share), against the memory limit.
    if (std::string m = over_memory_limit(
            objects_counted_ * kBytesPerObject,
            "the scene's " + std::to_string(objects_counted_) + " objects");
        !m.empty())
        fail_at(src, node, m);
}

void ObjectBuilder::build(const Source& src, const YAML::Node& node) {
    build_object(src, node, Transform(), nullptr, 0);
}

uint64_t ObjectBuilder::expanded_size(const Source& src, const YAML::Node& node,
                                      int depth) {
    if (!node.IsMap() || depth > kMaxNesting) return 1;
    // The nodes an alias names are one node: its size is counted once per file offset.
    auto key = std::make_pair(src.file, node.Mark().pos);
    if (auto it = expanded_sizes_.find(key); it != expanded_sizes_.end())
        return it->second;
    // Every list of mappings under any key counts, not only `children`: the count comes
    // before any check, so a misspelt key or type must not hide what is below it.
    uint64_t n = 1;
    for (auto it = node.begin(); it != node.end(); ++it) {
        YAML::Node v = it->second;  // a copy: `it->second` lives in a temporary
        if (!v.IsSequence()) continue;
        for (const YAML::Node& c : v)
            if (c.IsMap())
                n = std::min(n + expanded_size(src, c, depth + 1), kMaxObjects + 1);
    }
    expanded_sizes_.emplace(key, n);
    return n;
}

void ObjectBuilder::build_object(const Source& src, const YAML::Node& node,
                                 const Transform& parent, const Material* inherited,
                                 int depth) {
    if (depth > kMaxNesting)
        fail_at(src, node,
                "objects nest deeper than " + std::to_string(kMaxNesting) + " levels");
    Params p(src, node, "object");
    YAML::Node type_node = p.require("type");
    std::string type = p.string("type");
    const ObjectType* kind = find_object_type(type);
    if (!kind)
        fail_at(
            src, type_node,
            "unknown object type '" + type + "'" + suggestion(type, object_type_names()));
    Params q(src, node, type);
    q.has("type");
    std::string name = q.string("name", "");
    YAML::Node tnode = q.get("transform"), tend = q.get("transform_end"),
               keys = q.get("keyframes");
    bool rebuilding = moving_node_ && moving_node_->is(node);
    if ((tend.IsDefined() || keys.IsDefined()) && !rebuilding) {
        build_moving(q, parent, inherited, depth);
        return;
    }
    // A medium inside: its boundary is a surface of the object's material, or, without
    // one, an interface that rays cross unchanged.
    const Medium* interior = nullptr;
    YAML::Node interior_node = q.get("interior");
    if (interior_node.IsDefined()) {
        std::string mname = q.string("interior");
        interior = scene_->find_medium(mname);
        if (!interior)
            fail_at(src, interior_node,
                    "interior: no medium named '" + mname + "' (media: defines them)");
    }
    const Material* mat = q.has("material") ? material(src, q.get("material"))
                          : interior        ? interface_material()
                                            : inherited;
    Transform xf = parent;
    if (rebuilding) {
        moving_node_ = nullptr;  // the object in its own frame; the motion is above it
    } else if (tnode.IsDefined()) {
        xf = parent * read_transform(src, tnode);
    }

    ObjectContext ctx{src, q, type, xf, mat, interior, interior_node, depth};
    std::unique_ptr<Shape> shape = (this->*kind->create)(ctx);
    q.finish();
    if (interior && !shape)
        fail_at(
            src, interior_node,
            "interior: a " + type +
                " cannot hold a medium here (give it to one closed object, or to a CSG "
                "solid)");
    if (interior && mat && !mat->is_interface() && mat->interior_ior() <= 0)
        fail_at(
            src, interior_node,
            "interior: the object's material has no inside for a medium (it is opaque "
            "or a thin sheet): give it a dielectric, or no material for a boundary "
            "without a surface");
    if (shape && interior) {
        if (type == "julia" || type == "mandelbulb")
            fail_at(src, interior_node,
                    "interior: a " + type +
                        " cannot hold a medium yet: its distance-estimated surface is "
                        "found only from outside, so a ray inside would never leave");
        if (!shape->closed())
            fail_at(
                src, interior_node,
                "interior: a " + type +
                    " is not a closed solid, so it cannot hold a medium (use a sphere, "
                    "box, capped cylinder or cone, closed mesh or CSG solid)");
        shape->interior = interior;
        scene_->media_used = true;
    }
    if (shape) {
        if (!shape->material) shape->material = mat;
        // A cut-out of an analytic shape (meshes test theirs per triangle, in
        // build_mesh; groups, instances and CSG pass the material on to their members).
        if (kind->surface && shape->material && shape->material->alpha_mask) {
            if (in_csg_) {
                warn_at(src, node,
                        type +
                            ": a CSG child is not cut out (it must stay a closed "
                            "solid); its material's 'alpha' is ignored");
            } else if (shape->interior) {
                fail_at(src, interior_node,
                        "interior: this " + type +
                            " is cut out by its material's 'alpha', so it is not a "
                            "closed solid and cannot hold a medium");
            } else {
                const SurfaceMask* m = shape->material->alpha_mask.get();
                const Material* own = shape->material;
                shape = std::make_unique<MaskedShape>(std::move(shape), m);
                shape->material = own;
            }
        }
        shape->name = name;
        add(std::move(shape));
    }
}

// --- the object types: one entry each, the name written once ---

const std::vector<ObjectBuilder::ObjectType>& ObjectBuilder::object_types() {
    // surface: a shape of its own, which a material's alpha cuts out (meshes cut
    // theirs per triangle; groups, CSG and instances hand the material on).
    static const std::vector<ObjectType> types = {
        {"sphere", &ObjectBuilder::create_sphere, true},
        {"plane", &ObjectBuilder::create_plane, true},
        {"box", &ObjectBuilder::create_box, true},
        {"triangle", &ObjectBuilder::create_mesh, false},
        {"mesh", &ObjectBuilder::create_mesh, false},
        {"rectangle", &ObjectBuilder::create_rectangle, true},
        {"disk", &ObjectBuilder::create_disk, true},
        {"cylinder", &ObjectBuilder::create_quadric_of_revolution, true},
        {"cone", &ObjectBuilder::create_quadric_of_revolution, true},
        {"torus", &ObjectBuilder::create_torus, true},
        {"blob", &ObjectBuilder::create_blob, true},
        {"julia", &ObjectBuilder::create_julia, true},
        {"mandelbulb", &ObjectBuilder::create_mandelbulb, true},
        {"bezier_patches", &ObjectBuilder::create_bezier_patches, true},
        {"group", &ObjectBuilder::create_group, false},
        {"union", &ObjectBuilder::create_csg, false},
        {"intersection", &ObjectBuilder::create_csg, false},
        {"difference", &ObjectBuilder::create_csg, false},
        {"instance", &ObjectBuilder::create_instance, false},
    };
    return types;
}

const ObjectBuilder::ObjectType* ObjectBuilder::find_object_type(
    const std::string& name) {
    return find_named(object_types(), name);
}

std::vector<std::string> object_type_names() {
    return names_of(ObjectBuilder::object_types());
}

std::unique_ptr<Shape> ObjectBuilder::create_sphere(ObjectContext& ctx) {
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    Point3 center = q.point("center", {0, 0, 0});
    Real r = q.positive("radius", 1);
    SphereCut cut;
    cut.y_min = q.number("y_min", -r);
    cut.y_max = q.number("y_max", r);
    if (!(std::max(cut.y_min, -r) < std::min(cut.y_max, r)))
        q.fail(q.has("y_max") ? "y_max" : "y_min",
               "y_min and y_max keep nothing of the sphere (they must overlap "
               "[-radius, radius], y_min below y_max)");
    cut.phi_max = read_phi_max(q);
    return std::make_unique<Sphere>(xf, center, r, cut);
}

std::unique_ptr<Shape> ObjectBuilder::create_plane(ObjectContext& ctx) {
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    Vector3 n = q.vector("normal", {0, 1, 0});
    if (!(length(n) > 0)) q.fail("normal", "the normal is the zero vector");
    return std::make_unique<Plane>(xf, q.point("point", {0, 0, 0}), Normal3(n));
}

std::unique_ptr<Shape> ObjectBuilder::create_box(ObjectContext& ctx) {
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    Point3 lo = q.point("min", {-1, -1, -1}), hi = q.point("max", {1, 1, 1});
    for (int a = 0; a < 3; ++a)
        if (!(lo[a] < hi[a]))
            q.fail("max",
                   "each coordinate of max must exceed min's (a box of zero or "
                   "negative size)");
    return std::make_unique<Box>(xf, lo, hi);
}

std::unique_ptr<Shape> ObjectBuilder::create_rectangle(ObjectContext& ctx) {
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    Point3 corner = q.point("corner", {-0.5, 0, 0.5});
    Vector3 u = q.vector("u", {1, 0, 0}), v = q.vector("v", {0, 0, -1});
    if (!(length(cross(u, v)) > 0)) q.fail("v", "u and v span no area");
    return std::make_unique<Rectangle>(xf, corner, u, v);
}

std::unique_ptr<Shape> ObjectBuilder::create_disk(ObjectContext& ctx) {
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    Real r = q.positive("radius", 1), inner = q.non_negative("inner_radius", 0);
    if (!(inner < r)) q.fail("inner_radius", "inner_radius must be below the radius");
    bool pbrt_v = q.choice("v", "radius", {"radius", "pbrt"}) == "pbrt";
    return std::make_unique<Disk>(xf, r, inner, read_phi_max(q), pbrt_v);
}

std::unique_ptr<Shape> ObjectBuilder::create_quadric_of_revolution(ObjectContext& ctx) {
    Params& q = ctx.q;
    const std::string& type = ctx.type;
    const Transform& xf = ctx.xf;
    std::unique_ptr<Shape> shape;
    double r = q.positive("radius", 1), h = q.positive("height", 1);
    bool capped = q.boolean("capped", true);
    if (type == "cylinder")
        shape = std::make_unique<Cylinder>(xf, r, h, capped, read_phi_max(q));
    else
        shape = std::make_unique<Cone>(xf, r, h, capped);
    return shape;
}

std::unique_ptr<Shape> ObjectBuilder::create_blob(ObjectContext& ctx) {
    const Source& src = ctx.src;
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    double threshold = q.positive("threshold", 0.5);
    YAML::Node els = q.require("elements");
    if (!els.IsSequence() || els.size() == 0)
        fail_at(src, els,
                "blob.elements: expected a list of elements, found " + describe(els));
    std::vector<BlobElement> elements;
    for (const YAML::Node& e : els) {
        Params ep(src, e, "blob element");
        BlobElement b;
        b.center = ep.point("center", {0, 0, 0});
        b.radius = ep.positive("radius", 1);
        b.strength = ep.number("strength", 1);
        ep.finish();
        elements.push_back(b);
    }
    return std::make_unique<Blob>(xf, std::move(elements), threshold);
}

std::unique_ptr<Shape> ObjectBuilder::create_julia(ObjectContext& ctx) {
    const Source& src = ctx.src;
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    Real c[4] = {-0.2, 0.6, 0.2, 0.0};
    if (YAML::Node cn = q.get("c"); cn.IsDefined()) {
        if (!cn.IsSequence() || cn.size() != 4)
            fail_at(src, cn,
                    "julia.c: expected a quaternion [a, b, c, d], found " + describe(cn));
        for (int i = 0; i < 4; ++i) c[i] = read_number(src, cn[i], "julia.c");
    }
    int it = static_cast<int>(q.integer("iterations", 12, 1, 1000));
    double slice = q.number("slice", 0);
    double accuracy = q.positive("accuracy", 1e-4);
    return std::make_unique<JuliaSet>(xf, c, it, slice, accuracy);
}

std::unique_ptr<Shape> ObjectBuilder::create_mandelbulb(ObjectContext& ctx) {
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    double power = q.positive("power", 8);
    int it = static_cast<int>(q.integer("iterations", 12, 1, 1000));
    double accuracy = q.positive("accuracy", 1e-4);
    return std::make_unique<Mandelbulb>(xf, power, it, accuracy);
}

std::unique_ptr<Shape> ObjectBuilder::create_bezier_patches(ObjectContext& ctx) {
    const Source& src = ctx.src;
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    std::vector<BezierNet> nets;
    if (q.has("file")) {
        YAML::Node f = q.get("file");
        fs::path path = fs::path(src.dir) / q.string("file");
        try {
            nets = read_bpt(path.string(), path.string());
        } catch (const MeshError& e) {
            fail_at(src, f,
                    std::string("bezier_patches.file: cannot load '") + q.string("file") +
                        "': " + e.what());
        }
        if (q.has("patches"))
            q.fail("patches", "give either 'file' or inline 'patches', not both");
    } else {
        YAML::Node ps = q.require("patches");
        if (!ps.IsSequence() || ps.size() == 0)
            fail_at(src, ps,
                    "bezier_patches.patches: expected a list of patches, found " +
                        describe(ps));
        for (const YAML::Node& p : ps) {
            if (!p.IsSequence() || p.size() != 16)
                fail_at(src, p,
                        "bezier_patches.patches: a bicubic patch has 16 control "
                        "points, found " +
                            describe(p));
            BezierNet net;
            for (int i = 0; i < 16; ++i)
                net[i] = Point3(read_vector(src, p[i], "bezier_patches.patches"));
            nets.push_back(net);
        }
    }
    int split = static_cast<int>(q.integer("split", 8, 1, 64));
    return std::make_unique<BezierPatches>(xf, nets, split);
}

std::unique_ptr<Shape> ObjectBuilder::create_torus(ObjectContext& ctx) {
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    return std::make_unique<Torus>(xf, q.positive("major", 1), q.positive("minor", 0.25));
}

std::unique_ptr<Shape> ObjectBuilder::create_mesh(ObjectContext& ctx) {
    const Source& src = ctx.src;
    Params& q = ctx.q;
    const std::string& type = ctx.type;
    const Transform& xf = ctx.xf;
    const Material* mat = ctx.mat;
    const YAML::Node& interior_node = ctx.interior_node;
    mesh_interior_ = ctx.interior;  // build_mesh adds the mesh itself
    build_mesh(q, xf, mat, q.has("material"));
    mesh_interior_ = nullptr;
    if (ctx.interior) {
        if (!last_mesh_ || !last_mesh_->closed())
            fail_at(src, interior_node,
                    "interior: this " + type +
                        " is not closed (every edge shared by exactly two triangles), "
                        "so it cannot hold a medium");
        last_mesh_->interior = ctx.interior;
        scene_->media_used = true;
        ctx.interior = nullptr;  // placed
    }
    return nullptr;  // build_mesh added it
}

std::unique_ptr<Shape> ObjectBuilder::create_group(ObjectContext& ctx) {
    const Source& src = ctx.src;
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    const Material* mat = ctx.mat;
    int depth = ctx.depth;
    std::unique_ptr<Shape> shape;
    // Inside CSG a group is the union of its members: no separate hierarchy node.
    BoundsKind kind = read_bounds(q, "aabb");
    // Inside CSG, and past the deepest instance nesting a hit can record, the
    // members join the parent's list.
    if (in_csg_ || instance_depth_ >= kMaxInstanceDepth) kind = BoundsKind::kNone;
    YAML::Node children = q.require("children");
    if (!children.IsSequence())
        fail_at(
            src, children,
            "group.children: expected a list of objects, found " + describe(children));
    if (kind == BoundsKind::kNone) {
        // No bounding volume: the children join the parent's list, transforms
        // composed.
        for (const YAML::Node& c : children) build_object(src, c, xf, mat, depth + 1);
    } else {
        // A node of the hierarchy: its children in its own frame, behind its volume.
        auto* outer = target_;
        std::vector<std::unique_ptr<Shape>> inner;
        target_ = &inner;
        ++instance_depth_;
        for (const YAML::Node& c : children)
            build_object(src, c, Transform(), mat, depth + 1);
        --instance_depth_;
        target_ = outer;
        if (!inner.empty()) {
            auto proto = std::make_shared<Prototype>(std::move(inner));
            scene_->prototypes.push_back(proto);
            shape = std::make_unique<Instance>(proto, xf, kind);
        }
    }
    return shape;
}

std::unique_ptr<Shape> ObjectBuilder::create_csg(ObjectContext& ctx) {
    const Source& src = ctx.src;
    Params& q = ctx.q;
    const std::string& type = ctx.type;
    const Transform& xf = ctx.xf;
    const Material* mat = ctx.mat;
    int depth = ctx.depth;
    YAML::Node children = q.require("children");
    if (!children.IsSequence() || children.size() == 0)
        fail_at(src, children,
                type + ".children: expected a list of one or more solids, found " +
                    describe(children));
    std::vector<std::unique_ptr<Shape>> solids;
    for (const YAML::Node& c : children) {
        // Each child in its own list, so that it can be checked and named.
        auto* outer = target_;
        bool outer_csg = in_csg_;
        std::vector<std::unique_ptr<Shape>> built;
        target_ = &built;
        in_csg_ = true;
        build_object(src, c, xf, mat, depth + 1);
        target_ = outer;
        in_csg_ = outer_csg;
        if (built.empty())
            fail_at(src, c,
                    type +
                        ": this child holds no solid (an empty group, or an "
                        "instance of an empty definition)");
        for (const auto& s : built)
            if (!s->closed())
                fail_at(src, c,
                        type + ": a " + s->type_name() +
                            " is not a closed solid, so it cannot be a CSG child (use a "
                            "sphere, box, capped cylinder or cone, closed mesh, plane or "
                            "CSG node)");
        if (built.size() == 1) {
            solids.push_back(std::move(built[0]));
        } else if (!built.empty()) {  // a group: the union of its members
            solids.push_back(std::make_unique<Csg>(CsgOp::kUnion, std::move(built)));
            solids.back()->material = mat;
        }
    }
    CsgOp op = type == "union"          ? CsgOp::kUnion
               : type == "intersection" ? CsgOp::kIntersection
                                        : CsgOp::kDifference;
    return std::make_unique<Csg>(op, std::move(solids));
}

std::unique_ptr<Shape> ObjectBuilder::create_instance(ObjectContext& ctx) {
    const Source& src = ctx.src;
    Params& q = ctx.q;
    const Transform& xf = ctx.xf;
    const Material* mat = ctx.mat;
    int depth = ctx.depth;
    std::unique_ptr<Shape> shape;
    YAML::Node of = q.require("of");
    std::string def = q.string("of");
    auto it = definition_nodes_.find(def);
    if (it == definition_nodes_.end())
        fail_at(src, of,
                "undefined definition '" + def + "'" +
                    suggestion(def, keys_of(definition_nodes_)));
    if (std::find(definitions_open_.begin(), definitions_open_.end(), def) !=
        definitions_open_.end())
        fail_at(src, of,
                "instance loop: definition '" + def + "' contains an instance of itself");
    BoundsKind kind = read_bounds(q, "aabb");
    // One prototype per definition and inherited material, shared by every instance:
    // its acceleration structure is built once.
    auto key = std::make_pair(def, mat);
    auto found = prototypes_.find(key);
    if (found == prototypes_.end() && instance_depth_ < kMaxInstanceDepth) {
        definitions_open_.push_back(def);
        auto* outer = target_;
        std::vector<std::unique_ptr<Shape>> inner;
        target_ = &inner;
        ++instance_depth_;
        count(it->second.src, it->second.value);
        build_object(it->second.src, it->second.value, Transform(), mat, depth + 1);
        --instance_depth_;
        target_ = outer;
        definitions_open_.pop_back();
        auto proto = std::make_shared<Prototype>(std::move(inner));
        scene_->prototypes.push_back(proto);
        found = prototypes_.emplace(key, proto).first;
    }
    if (found == prototypes_.end() ||
        instance_depth_ + found->second->levels() > kMaxInstanceDepth) {
        // Deeper than a hit's instance path can record: this level is built in
        // place, its transform composed into the definition's objects.
        definitions_open_.push_back(def);
        count(it->second.src, it->second.value);
        build_object(it->second.src, it->second.value, xf, mat, depth + 1);
        definitions_open_.pop_back();
    } else if (!found->second->shapes().empty()) {
        shape = std::make_unique<Instance>(found->second, xf, kind);
    }
    return shape;
}

void ObjectBuilder::build_moving(Params& q, const Transform& parent,
                                 const Material* inherited, int depth) {
    const Source& src = q.source();
    YAML::Node tnode = q.get("transform"), tend = q.get("transform_end"),
               keys = q.get("keyframes");
    if (in_csg_)
        q.fail(tend.IsDefined() ? "transform_end" : "keyframes",
               "a CSG child cannot move (move the whole CSG object instead)");
    std::vector<AnimatedTransform::Keyframe> frames;
    if (keys.IsDefined()) {
        if (tend.IsDefined() || tnode.IsDefined())
            q.fail("keyframes",
                   "give either 'keyframes' or 'transform' and "
                   "'transform_end', not both");
        if (!keys.IsSequence() || keys.size() == 0)
            fail_at(src, keys,
                    "keyframes: expected a list of {time, transform}, found " +
                        describe(keys));
        for (const YAML::Node& k : keys) {
            Params kp(src, k, "keyframe");
            double t = kp.number("time");
            YAML::Node kt = kp.get("transform");
            Transform x = kt.IsDefined() ? read_transform(src, kt) : Transform();
            kp.finish();
            if (!frames.empty() && !(t > frames.back().time))
                fail_at(src, k, "keyframes: the times must increase");
            frames.push_back({t, x});
        }
    } else {
        // transform at the shutter's opening, transform_end at its closing.
        const CameraDesc& cam = scene_->camera_desc;
        Transform start = tnode.IsDefined() ? read_transform(src, tnode) : Transform();
        Transform end = read_transform(src, tend);
        frames.push_back({cam.shutter_open, start});
        if (cam.shutter_close > cam.shutter_open)
            frames.push_back({cam.shutter_close, end});
    }
    if (instance_depth_ >= kMaxInstanceDepth)
        q.fail("the moving object is nested too deeply in groups and instances");
    // The object itself, in its own frame, into a prototype that the motion places.
    auto* outer = target_;
    std::vector<std::unique_ptr<Shape>> inner;
    target_ = &inner;
    moving_node_ = &q.node();
    ++instance_depth_;
    build_object(src, q.node(), Transform(), inherited, depth + 1);
    --instance_depth_;
    moving_node_ = nullptr;
    target_ = outer;
    if (inner.empty()) return;
    auto proto = std::make_shared<Prototype>(std::move(inner));
    scene_->prototypes.push_back(proto);
    auto shape = std::make_unique<MovingInstance>(proto, parent,
                                                  AnimatedTransform(std::move(frames)));
    shape->material = inherited;
    shape->name = q.string("name", "");
    add(std::move(shape));
}

void ObjectBuilder::add(std::unique_ptr<Shape> shape) {
    if (!shape->material) shape->material = scene_->default_material();
    if (target_)
        target_->push_back(std::move(shape));
    else
        scene_->add_shape(std::move(shape));
}

void ObjectBuilder::warn_at(const Source& src, const YAML::Node& where,
                            const std::string& msg) {
    std::string w = warning_at(src, where, msg);
    if (std::find(scene_->warnings.begin(), scene_->warnings.end(), w) ==
        scene_->warnings.end())
        scene_->warnings.push_back(w);
}

void ObjectBuilder::mtl_materials(const Source& src, const YAML::Node& where,
                                  const std::string& dir,
                                  const std::vector<MtlMaterial>& mtls,
                                  const Material* inherited, MeshData* mesh) {
    // Each MTL material is the inherited (or default) chapter material with the file's
    // diffuse colour or map, specular terms and emission.
    for (const MtlMaterial& mtl : mtls) {
        auto m = std::make_shared<PhongMaterial>();
        if (inherited) m->chapter = inherited->chapter;
        m->name = mtl.name;
        // A map as a texture: its image with -s and -o on (u, v) (as a scene's
        // uv_scale and uv_offset), repeating or, with -clamp, held at the edges.
        auto map_texture = [&](const MtlMap& map, bool srgb) {
            return uv_image_texture(
                load_image(src, where, (fs::path(dir) / map.file).string(), srgb),
                {map.scale[0], map.scale[1]}, {map.offset[0], map.offset[1]},
                map.clamp ? TextureWrap::kClamp : TextureWrap::kRepeat);
        };
        auto warn = [&](const std::string& w) {
            warn_at(src, where, "material '" + mtl.name + "' of the MTL file: " + w);
        };
        m->chapter.color =
            mtl.map_kd ? map_texture(mtl.map_kd, true) : constant_texture(mtl.kd);
        if (mtl.map_ke) {
            // The map times Ke, or the map alone where the file gives no Ke.
            Color k = mtl.ke.is_black() ? Color(1) : mtl.ke;
            m->emission = std::make_shared<ProductTexture>(map_texture(mtl.map_ke, true),
                                                           constant_texture(k));
            m->chapter.emission = m->emission->average();
        } else if (!mtl.ke.is_black()) {
            m->chapter.emission = mtl.ke;
            m->emission = constant_texture(mtl.ke);
        }
        if (mtl.norm) m->normal_map = map_texture(mtl.norm, false);
        if (mtl.map_d) {
            // A dissolve map cuts the surface (as pbrt-v4's alpha: kept with the map's
            // probability), read as plain numbers, the mean of its channels.
            if (m->emission)
                warn("map_d: an emitting material is not cut out");
            else
                m->alpha_mask = std::make_shared<AlphaMask>(
                    FloatTexture(map_texture(mtl.map_d, false)), -1.0);
        }
        for (const std::string& k : mtl.unread_maps) warn(k + " is not read");
        // The illumination models (illum 0-10 of the MTL specification) as the chapter's
        // terms: a highlight Ks^Ns from 2 on, a mirror of Ks for 3 and 5, refraction of
        // index Ni for 4, 6, 7 and 9; a dissolve d < 1 lets 1 - d through (tinted by Tf),
        // bent by Ni only under the refracting models.
        auto clamp01 = [](Color c) {
            for (int k = 0; k < 3; ++k)
                c[k] = std::clamp(std::isfinite(c[k]) ? c[k] : 0.0, 0.0, 1.0);
            return c;
        };
        int illum = mtl.illum;
        Color ks = clamp01(mtl.ks);
        bool highlight = illum < 0 ? !ks.is_black() : illum >= 2;
        bool mirror = illum == 3 || illum == 4 || illum == 5 || illum == 6 || illum == 7;
        bool refract = illum == 4 || illum == 6 || illum == 7 || illum == 9;
        if (highlight && !ks.is_black()) {
            m->chapter.specular = 1;
            m->chapter.specular_color = ks;
            if (mtl.ns > 0 && std::isfinite(mtl.ns))
                m->chapter.shininess = std::min(mtl.ns, 10000.0);
        }
        if (mirror) m->chapter.reflect = ks;
        double d = std::isfinite(mtl.d) ? std::clamp(mtl.d, 0.0, 1.0) : 1.0;
        double ni = std::isfinite(mtl.ni) && mtl.ni >= 1 ? std::min(mtl.ni, 10.0) : 1.0;
        if (refract && d >= 1) d = 0;  // a refracting model without a dissolve: clear
        if (d < 1) {
            m->chapter.transmit = clamp01(mtl.tf) * (1 - d);
            m->chapter.diffuse *= d;
            m->chapter.ior = refract ? ni : 1;
            m->chapter.fresnel = illum == 5 || illum == 7;
            m->chapter.opacity = d;
        }

        mesh->materials.push_back(m.get());
        scene_->materials.push_back(m);
    }
    // Faces without a usemtl take the object's own material: one more slot, filled by
    // the mesh with its own material.
    if (!mtls.empty()) mesh->materials.push_back(nullptr);
}

BoundsKind ObjectBuilder::read_bounds(Params& q, const std::string& def) {
    std::string b = q.choice("bounds", def, {"none", "sphere", "aabb", "obb", "slabs"});
    if (b == "none") return BoundsKind::kNone;
    if (b == "sphere") return BoundsKind::kSphere;
    if (b == "obb") return BoundsKind::kObb;
    if (b == "slabs") return BoundsKind::kSlabs;
    return BoundsKind::kAabb;
}

void ObjectBuilder::build_mesh(Params& q, const Transform& xf, const Material* mat,
                               bool explicit_material) {
    const Source& src = q.source();
    MeshData mesh;
    bool from_gltf = false;
    bool is_triangle = q.node()["type"].Scalar() == "triangle";
    std::string smooth = "auto";
    if (is_triangle) {
        YAML::Node v = q.require("vertices");
        if (!v.IsSequence() || v.size() != 3)
            fail_at(src, v, "triangle.vertices: expected 3 points, found " + describe(v));
        for (const YAML::Node& p : v)
            mesh.positions.emplace_back(read_vector(src, p, "triangle.vertices"));
        mesh.indices.push_back({0, 1, 2});
    } else {
        smooth = q.choice("smooth", "auto", {"auto", "true", "false"});
        if (q.has("file")) {
            YAML::Node f = q.get("file");
            std::string file = q.string("file");
            fs::path path = fs::path(src.dir) / file;
            std::string ext = path.extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
            if (ext == ".gz") {  // mesh.ply.gz: a compressed PLY
                std::string inner = path.stem().extension().string();
                std::transform(inner.begin(), inner.end(), inner.begin(), ::tolower);
                if (inner == ".ply") ext = inner;
            }
            try {
                if (ext == ".ply") {
                    mesh = read_ply(path.string(), path.string());
                } else if (ext == ".serialized") {
                    int index = static_cast<int>(q.integer("shape_index", 0, 0, 1 << 30));
                    mesh = read_serialized(path.string(), path.string(), index,
                                           smooth == "false");
                } else if (ext == ".obj") {
                    std::vector<MtlMaterial> mtls;
                    mesh = read_obj(path.string(), path.string(), &mtls);
                    if (explicit_material) {
                        // The scene's own material wins over the file's.
                        mesh.face_material.clear();
                    } else {
                        mtl_materials(src, f, path.parent_path().string(), mtls, mat,
                                      &mesh);
                    }
                } else if (ext == ".gltf" || ext == ".glb") {
                    GltfAsset asset = read_gltf(path.string(), path.string());
                    from_gltf = true;
                    std::vector<uint32_t> faces = std::move(asset.mesh.face_material);
                    mesh = std::move(asset.mesh);
                    mesh.face_material.clear();
                    for (const std::string& w : asset.warnings)
                        warn_at(src, f, path.string() + ": " + w);
                    if (!explicit_material) {
                        // Faces keep their primitives' materials (one per slot).
                        mesh.face_material = std::move(faces);
                        gltf_materials(src, f, asset, &mesh);
                    }
                } else {
                    fail_at(src, f,
                            "mesh.file: unsupported mesh format '" + ext +
                                "' (expected .obj, .ply, .ply.gz, .serialized, .gltf or "
                                ".glb)");
                }
            } catch (const MeshError& e) {
                fail_at(
                    src, f,
                    std::string("mesh.file: cannot load '") + file + "': " + e.what());
            }
            for (const char* k : {"positions", "indices", "normals", "uvs"})
                if (q.has(k)) q.fail(k, "give either 'file' or inline data, not both");
        } else {
            YAML::Node pos = q.require("positions");
            if (!pos.IsSequence())
                fail_at(src, pos, "mesh.positions: expected a list of points");
            for (const YAML::Node& p : pos)
                mesh.positions.emplace_back(read_vector(src, p, "mesh.positions"));
            YAML::Node idx = q.require("indices");
            if (!idx.IsSequence())
                fail_at(src, idx, "mesh.indices: expected a list of faces");
            for (const YAML::Node& face : idx) {
                if (!face.IsSequence() || face.size() < 3)
                    fail_at(src, face,
                            "mesh.indices: expected a face of 3 or more vertex indices, "
                            "found " +
                                describe(face));
                std::vector<uint32_t> poly;
                for (const YAML::Node& i : face) {
                    long long v = read_integer(src, i, "mesh.indices");
                    if (v < 0 || v >= static_cast<long long>(mesh.positions.size()))
                        fail_at(src, i,
                                "mesh.indices: index " + std::to_string(v) +
                                    " is out of range: there are " +
                                    std::to_string(mesh.positions.size()) + " positions");
                    poly.push_back(static_cast<uint32_t>(v));
                }
                for (size_t j = 2; j < poly.size(); ++j)
                    mesh.indices.push_back({poly[0], poly[j - 1], poly[j]});
            }
            if (YAML::Node n = q.get("normals"); n.IsDefined()) {
                if (!n.IsSequence() || n.size() != mesh.positions.size())
                    fail_at(src, n,
                            "mesh.normals: expected one normal per position (" +
                                std::to_string(mesh.positions.size()) + "), found " +
                                describe(n));
                for (const YAML::Node& v : n)
                    mesh.normals.emplace_back(read_vector(src, v, "mesh.normals"));
            }
            if (YAML::Node n = q.get("uvs"); n.IsDefined()) {
                if (!n.IsSequence() || n.size() != mesh.positions.size())
                    fail_at(src, n,
                            "mesh.uvs: expected one uv per position (" +
                                std::to_string(mesh.positions.size()) + "), found " +
                                describe(n));
                for (const YAML::Node& v : n) {
                    if (!v.IsSequence() || v.size() != 2)
                        fail_at(src, v,
                                "mesh.uvs: expected [u, v], found " + describe(v));
                    mesh.uvs.push_back({read_number(src, v[0], "mesh.uvs"),
                                        read_number(src, v[1], "mesh.uvs")});
                }
            }
        }
    }
    if (mesh.indices.empty()) q.fail("the mesh has no faces");
    if (is_triangle) {
        const auto& p = mesh.positions;
        if (!(length(cross(p[1] - p[0], p[2] - p[0])) > 0))
            q.fail("vertices", "the triangle is degenerate (zero area)");
    }
    if (!is_triangle) {
        // A Loop subdivision surface (pbrt-v4's loopsubdiv): `subdivide` levels, each
        // four triangles per triangle, then the limit surface with smooth normals.
        int levels = static_cast<int>(q.integer("subdivide", 0, 0, 10));
        if (levels > 0) {
            uint64_t faces = uint64_t(mesh.indices.size()) << (2 * levels);
            if (faces > (uint64_t(1) << 28))
                q.fail("subdivide", "the subdivided mesh would have " +
                                        std::to_string(faces) +
                                        " triangles (more than 2^28)");
            if (std::string m = over_memory_limit(faces * 160, "the subdivided mesh");
                !m.empty())
                q.fail("subdivide", m);
            if (from_gltf)
                q.fail("subdivide",
                       "a glTF mesh is not subdivided (its per-corner colours would not "
                       "follow the new triangles)");
            mesh = loop_subdivide(mesh, levels);
        }
    }
    if (YAML::Node cu = q.get("corner_uvs"); cu.IsDefined()) {
        // The uvs of every triangle's corners where the mesh has none.
        if (!cu.IsSequence() || cu.size() != 3)
            fail_at(src, cu,
                    "mesh.corner_uvs: expected three [u, v], found " + describe(cu));
        std::array<Point2, 3> c;
        for (int k = 0; k < 3; ++k) {
            if (!cu[k].IsSequence() || cu[k].size() != 2)
                fail_at(src, cu[k],
                        "mesh.corner_uvs: expected [u, v], found " + describe(cu[k]));
            c[k] = {read_number(src, cu[k][0], "mesh.corner_uvs"),
                    read_number(src, cu[k][1], "mesh.corner_uvs")};
        }
        mesh.corner_uvs = c;
    }
    if (smooth == "false") mesh.normals.clear();
    if (smooth == "true" && mesh.normals.empty())
        mesh.normals = compute_vertex_normals(mesh);
    for (auto& m : mesh.materials)
        if (!m) m = mat;
    // Cut-outs: each material slot's alpha mask, and the mesh's own material's.
    auto mask = [](const Material* m) -> const SurfaceMask* {
        return m ? m->alpha_mask.get() : nullptr;
    };
    std::vector<const SurfaceMask*> masks;
    for (const Material* m : mesh.materials) masks.push_back(mask(m));
    auto shape = std::make_unique<TriangleMesh>(xf, std::move(mesh));
    shape->set_masks(std::move(masks), mask(mat));
    shape->material = mat;
    shape->name = q.string("name", "");
    last_mesh_ = shape.get();
    add(std::move(shape));
}

}  // namespace snell
