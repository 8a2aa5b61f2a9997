#include "snell/scene/scene.h"

#include <chrono>

namespace snell {

Shape* Scene::add_shape(std::unique_ptr<Shape> shape) {
    shape->id = static_cast<uint32_t>(shapes_.size());
    if (!shape->material) shape->material = default_material();
    shape_ptrs_.push_back(shape.get());
    shapes_.push_back(std::move(shape));
    return shapes_.back().get();
}

const Material* Scene::default_material() {
    if (!default_material_) {
        default_material_ = std::make_shared<Material>();
        default_material_->name = "default";
        materials.push_back(default_material_);
    }
    return default_material_.get();
}

bool Scene::prepare() {
    camera_ = Camera(camera_desc, options.width, options.height);
    auto start = std::chrono::steady_clock::now();
    for (const auto& p : prototypes)
        if (!p->build(options.accelerator)) return false;
    aggregate_ = make_aggregate(options.accelerator, shape_ptrs_);
    build_seconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return aggregate_ != nullptr;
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
