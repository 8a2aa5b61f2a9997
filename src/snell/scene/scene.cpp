#include "snell/scene/scene.h"

#include <chrono>
#include <map>

#include "snell/geometry/csg.h"
#include "snell/geometry/rectangle.h"
#include "snell/geometry/triangle_mesh.h"
#include "snell/math/random.h"
#include "snell/scene/input_error.h"

namespace snell {
namespace {

uint64_t path_key(const ShapeHit::Level* levels, size_t n) {
    uint64_t k = 0x9E3779B97F4A7C15ull;
    for (size_t i = 0; i < n; ++i)
        k = mix64(k ^ ((uint64_t(levels[i].shape) << 32) | levels[i].prim));
    return k;
}

const Material* material_of(const Shape& s, uint32_t prim) {
    if (auto* mesh = dynamic_cast<const TriangleMesh*>(&s))
        return mesh->material_of(prim);
    return s.material;
}

// Whether any primitive under these shapes emits (instances looked into once each).
bool has_emitter(const std::vector<const Shape*>& shapes,
                 std::map<const Prototype*, bool>* memo) {
    for (const Shape* s : shapes) {
        if (auto* inst = dynamic_cast<const Instance*>(s)) {
            const Prototype* p = &inst->prototype();
            auto it = memo->find(p);
            if (it == memo->end())
                it = memo->emplace(p, has_emitter(p->shapes(), memo)).first;
            if (it->second) return true;
            continue;
        }
        if (dynamic_cast<const Csg*>(s)) continue;
        for (uint32_t i = 0; i < s->primitive_count(); ++i) {
            const Material* m = material_of(*s, i);
            if (m && m->emissive()) return true;
        }
    }
    return false;
}

}  // namespace

Shape* Scene::add_shape(std::unique_ptr<Shape> shape) {
    shape->id = static_cast<uint32_t>(shapes_.size());
    if (!shape->material) shape->material = default_material();
    shape_ptrs_.push_back(shape.get());
    shapes_.push_back(std::move(shape));
    return shapes_.back().get();
}

const Material* Scene::default_material() {
    if (!default_material_) {
        default_material_ = std::make_shared<PhongMaterial>();
        default_material_->name = "default";
        materials.push_back(default_material_);
    }
    return default_material_.get();
}

bool Scene::prepare() {
    set_camera(camera_desc);
    environment_ = nullptr;
    for (const auto& l : lights)
        if (dynamic_cast<const EnvironmentLight*>(l.get())) {
            environment_ = l.get();
            break;
        }
    if (has_media() && options.integrator != "volpath")
        throw InputError(
            "snell: error: the scene has participating media (an object's interior or "
            "the camera's medium); they need the volpath integrator (render: "
            "{integrator: volpath}, or --integrator volpath), not '" +
            options.integrator + "'");
    bool transport = integrator_uses_light_transport(options.integrator);
    if (transport) {
        for (const auto& l : lights)
            if (!l->local_model_only.empty()) throw InputError(l->local_model_only);
        add_area_light_surfaces();
    } else if (!area_shapes_added_) {
        first_area_shape_ = shapes_.size();
    }
    auto start = std::chrono::steady_clock::now();
    for (const auto& p : prototypes)
        if (!p->build(options.accelerator)) return false;
    if (transport) {
        aggregate_ = make_aggregate(options.accelerator, shape_ptrs_);
    } else {
        // The chapter's area lights have no surface.
        std::vector<const Shape*> visible(shape_ptrs_.begin(),
                                          shape_ptrs_.begin() + first_area_shape_);
        aggregate_ = make_aggregate(options.accelerator, visible);
    }
    build_seconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!aggregate_) return false;
    if (transport) gather_transport_lights();
    return true;
}

void Scene::add_area_light_surfaces() {
    if (area_shapes_added_) return;
    area_shapes_added_ = true;
    first_area_shape_ = shapes_.size();
    for (const auto& l : lights) {
        auto* area = dynamic_cast<const AreaLight*>(l.get());
        if (!area) continue;
        auto m = std::make_shared<DiffuseMaterial>(constant_texture(Color(0)));
        m->name = "area light";
        m->chapter.diffuse = 0;
        m->emission = constant_texture(area->radiance());
        if (area->has_spectrum()) {
            m->emission_spectrum = area->spectrum();
            m->emission_spectrum_rgb = area->spectrum_rgb();
        }
        m->two_sided = area->two_sided();
        materials.push_back(m);
        auto rect = std::make_unique<Rectangle>(Transform(), area->corner(), area->u(),
                                                area->v());
        rect->material = m.get();
        rect->name = "area light";
        add_shape(std::move(rect));
    }
}

void Scene::gather_emitters(const std::vector<const Shape*>& shapes,
                            std::vector<ShapeHit::Level>& prefix,
                            std::shared_ptr<const Transform> xf) {
    std::map<const Prototype*, bool> memo;
    for (const Shape* s : shapes) {
        if (auto* inst = dynamic_cast<const Instance*>(s)) {
            if (!has_emitter(inst->prototype().shapes(), &memo)) continue;
            auto inner = std::make_shared<const Transform>(
                xf ? *xf * inst->world_from_local() : inst->world_from_local());
            prefix.push_back({s->id, 0});
            gather_emitters(inst->prototype().shapes(), prefix, inner);
            prefix.pop_back();
            continue;
        }
        if (dynamic_cast<const Csg*>(s)) continue;  // emission found by rays alone
        for (uint32_t i = 0; i < s->primitive_count(); ++i) {
            const Material* m = material_of(*s, i);
            if (!m || !m->emissive() || !(s->area(i) > 0)) continue;
            auto light = std::make_unique<ShapeLight>(s, i, m, xf);
            prefix.push_back({s->id, i});
            emitter_of_[path_key(prefix.data(), prefix.size())] = light.get();
            prefix.pop_back();
            transport_.push_back(light.get());
            owned_lights_.push_back(std::move(light));
        }
    }
}

void Scene::gather_transport_lights() {
    transport_.clear();
    infinite_.clear();
    owned_lights_.clear();
    emitter_of_.clear();
    bool environment = false;
    for (const auto& l : lights) {
        if (dynamic_cast<const AreaLight*>(l.get())) continue;  // its surface emits
        if (dynamic_cast<const EnvironmentLight*>(l.get())) environment = true;
        transport_.push_back(l.get());
    }
    // Without an environment light, rays that escape see the background: a uniform
    // environment of that radiance.
    if (!environment && !options.background.is_black()) {
        owned_lights_.push_back(
            std::make_unique<EnvironmentLight>(options.background, nullptr, 0));
        transport_.push_back(owned_lights_.back().get());
    }
    std::vector<ShapeHit::Level> prefix;
    gather_emitters(shape_ptrs_, prefix, nullptr);
    Bounds3 b = bounds();
    for (size_t i = 0; i < transport_.size(); ++i) {
        Light* l = const_cast<Light*>(transport_[i]);
        l->index = static_cast<uint32_t>(i);
        l->preprocess(b);
        if (l->type() == LightType::kInfinite) infinite_.push_back(l);
    }
    light_sampler_ = make_light_sampler(options.light_sampler, transport_);
}

const Light* Scene::area_light(const ShapeHit& hit) const {
    if (emitter_of_.empty()) return nullptr;
    ShapeHit::Level levels[kMaxInstanceDepth + 1];
    levels[0] = {hit.shape, hit.prim};
    for (uint32_t i = 0; i < hit.depth; ++i) levels[i + 1] = hit.inner[i];
    auto it = emitter_of_.find(path_key(levels, hit.depth + 1));
    return it == emitter_of_.end() ? nullptr : it->second;
}

uint64_t Scene::primitive_count() const {
    uint64_t n = 0;
    for (const auto& s : shapes_) n += s->primitive_count();
    return n;
}

uint64_t Scene::triangle_count() const {
    uint64_t n = 0;
    for (const auto& s : shapes_) n += s->triangle_count();
    return n;
}

Bounds3 Scene::bounds() const {
    Bounds3 b;
    for (const auto& s : shapes_)
        for (uint32_t i = 0; i < s->primitive_count(); ++i) {
            Bounds3 p = s->bounds(i);
            if (p.is_finite()) b.extend(p);
        }
    return b;
}

bool Scene::has_unbounded() const {
    for (const auto& s : shapes_)
        for (uint32_t i = 0; i < s->primitive_count(); ++i)
            if (!s->bounds(i).is_finite()) return true;
    return false;
}

}  // namespace snell

namespace snell {

const Medium* Scene::find_medium(const std::string& name) const {
    for (const auto& m : media)
        if (m->name() == name) return m.get();
    return nullptr;
}

void Scene::set_camera(const CameraDesc& desc) {
    // A camera path places the camera where it is when the shutter opens; between valid
    // keys it can still pass through a camera that makes no image.
    CameraDesc placed = camera_at(desc, desc.shutter_open);
    if (std::string why = camera_problem(placed); !why.empty())
        throw InputError("snell: error: the camera path at time " +
                         std::to_string(desc.shutter_open) + " gives a camera that " +
                         "cannot make an image: " + why);
    camera_desc = desc;
    camera_ = camera_for(placed, options);
}

}  // namespace snell
