// The render-time scene: immutable once prepare() has built the accelerator (Tungsten's
// TraceableScene). The loader fills it; the integrators only read it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "snell/accel/aggregate.h"
#include "snell/camera/camera.h"
#include "snell/geometry/shape.h"
#include "snell/lights/light.h"
#include "snell/scene/instance.h"
#include "snell/scene/render_options.h"
#include "snell/shading/material.h"

namespace snell {

class Scene {
  public:
    std::string name = "scene";
    RenderOptions options;
    CameraDesc camera_desc;
    std::vector<std::unique_ptr<Light>> lights;
    std::vector<std::shared_ptr<Material>> materials;  // keeps every material alive
    // Contents of groups and definitions; prepare() builds their accelerators too.
    std::vector<std::shared_ptr<Prototype>> prototypes;

    // Takes ownership; sets the shape's id.
    Shape* add_shape(std::unique_ptr<Shape> shape);
    const std::vector<const Shape*>& shapes() const { return shape_ptrs_; }
    const Shape& shape(uint32_t id) const { return *shapes_[id]; }
    // The default material of shapes that set none.
    const Material* default_material();

    // Builds the camera for options.width x options.height and the accelerator named by
    // options.accelerator; returns false for an unknown accelerator name.
    bool prepare();
    bool prepared() const { return aggregate_ != nullptr; }
    const Camera& camera() const { return camera_; }
    const Aggregate& aggregate() const { return *aggregate_; }
    double build_seconds() const { return build_seconds_; }

    bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
        return aggregate_->intersect(ray, tmin, tmax, hit);
    }
    bool occluded(const Ray& ray, Real tmin, Real tmax) const {
        return aggregate_->occluded(ray, tmin, tmax);
    }
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const {
        shapes_[hit.shape]->fill(ray, hit, isect);
    }

    // Counts and bounds for `snell info`.
    uint64_t primitive_count() const;
    uint64_t triangle_count() const;
    Bounds3 bounds() const;  // of bounded primitives
    bool has_unbounded() const;

  private:
    std::vector<std::unique_ptr<Shape>> shapes_;
    std::vector<const Shape*> shape_ptrs_;
    std::shared_ptr<Material> default_material_;
    Camera camera_;
    std::unique_ptr<Aggregate> aggregate_;
    double build_seconds_ = 0;
};

}  // namespace snell
