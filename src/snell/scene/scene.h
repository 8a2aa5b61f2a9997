// The render-time scene: immutable once prepare() has built the accelerator (Tungsten's
// TraceableScene). The loader fills it; the integrators only read it.
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "snell/accel/aggregate.h"
#include "snell/camera/camera.h"
#include "snell/geometry/shape.h"
#include "snell/lights/light.h"
#include "snell/lights/light_sampler.h"
#include "snell/media/medium.h"
#include "snell/scene/instance.h"
#include "snell/scene/render_options.h"
#include "snell/shading/material.h"

namespace snell {

// The camera `placed` makes for the image `o` renders (its crop window, if any).
inline Camera camera_for(const CameraDesc& placed, const RenderOptions& o) {
    if (!o.crop.active()) return Camera(placed, o.width, o.height);
    return Camera(placed, o.crop.full_width, o.crop.full_height, o.crop.x0, o.crop.y0,
                  o.width, o.height);
}

class Scene {
  public:
    std::string name = "scene";
    RenderOptions options;
    CameraDesc camera_desc;
    std::vector<std::unique_ptr<Light>> lights;
    std::vector<std::shared_ptr<Material>> materials;  // keeps every material alive
    // What the scene's files hold that snell reads but does not render (a glTF file's
    // animations, say): `file:line:column: warning: ...`, for the command line to print.
    std::vector<std::string> warnings;
    // Named participating media (`media:`), and the one around the camera (or none).
    std::vector<std::unique_ptr<Medium>> media;
    const Medium* camera_medium = nullptr;
    const Medium* find_medium(const std::string& name) const;
    bool has_media() const { return camera_medium || media_used; }
    bool media_used = false;  // some object has an interior medium or an interface
    // Some material or light is spectral (a dispersive glass, a light's spectrum), and
    // whether the scene set render.spectral itself (resolve_spectral()).
    bool spectral_used = false;
    bool spectral_asked = false;
    // Contents of groups and definitions; prepare() builds their accelerators too.
    std::vector<std::shared_ptr<Prototype>> prototypes;

    // Takes ownership; sets the shape's id.
    Shape* add_shape(std::unique_ptr<Shape> shape);
    const std::vector<const Shape*>& shapes() const { return shape_ptrs_; }
    const Shape& shape(uint32_t id) const { return *shapes_[id]; }
    // The default material of shapes that set none.
    const Material* default_material();

    // Builds the camera for options.width x options.height and the accelerator named by
    // options.accelerator; returns false for an unknown accelerator name. For a
    // physically based integrator it also makes area lights into emitting surfaces and
    // gathers every emitter into the lights that light transport samples; it throws
    // InputError when a light sets what only the chapter's model reads (attenuation).
    bool prepare();
    // Replaces the camera of a prepared scene (the frames of an animation); throws
    // InputError when desc gives no valid camera where its shutter opens.
    void set_camera(const CameraDesc& desc);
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
        isect->terminator_offset = Vector3();  // only smooth triangles set it
        shapes_[hit.shape]->fill(ray, hit, isect);
    }

    // --- light transport (after prepare() for a physically based integrator) ---
    // Every light a path can sample: point, spot, directional and environment lights,
    // and one per emitting primitive (area lights' surfaces, emissive objects).
    const std::vector<const Light*>& transport_lights() const { return transport_; }
    // The lights rays reach by escaping (environments; directional lights' Le is 0).
    const std::vector<const Light*>& infinite_lights() const { return infinite_; }
    const LightSampler* light_sampler() const { return light_sampler_.get(); }
    // The light of an emitting primitive a ray hit, or null (an emitter lights can't
    // sample: inside CSG, or of a shape without area sampling).
    const Light* area_light(const ShapeHit& hit) const;
    // The scene's environment light, if it has one (the Whitted integrator's rays that
    // escape see it).
    const Light* environment() const { return environment_; }

    // Counts and bounds for `snell info`.
    uint64_t primitive_count() const;
    uint64_t triangle_count() const;
    Bounds3 bounds() const;  // of bounded primitives
    bool has_unbounded() const;

  private:
    void add_area_light_surfaces();
    void gather_transport_lights();
    void gather_emitters(const std::vector<const Shape*>& shapes,
                         std::vector<ShapeHit::Level>& prefix,
                         std::shared_ptr<const Transform> xf);

    std::vector<std::unique_ptr<Shape>> shapes_;
    std::vector<const Shape*> shape_ptrs_;
    std::shared_ptr<Material> default_material_;
    Camera camera_;
    std::unique_ptr<Aggregate> aggregate_;
    double build_seconds_ = 0;
    // Shapes from first_area_shape_ on are area lights' surfaces (added once, seen only
    // by the physically based integrators).
    size_t first_area_shape_ = 0;
    bool area_shapes_added_ = false;
    std::vector<std::unique_ptr<Light>> owned_lights_;  // emitters, the background
    std::vector<const Light*> transport_, infinite_;
    std::unique_ptr<LightSampler> light_sampler_;
    std::unordered_map<uint64_t, const Light*> emitter_of_;  // hit path -> light
    const Light* environment_ = nullptr;
};

// Whether the named integrator reads materials as BSDFs and lights radiometrically
// (defined with the table of integrators).
bool integrator_uses_light_transport(const std::string& name);

}  // namespace snell
