// Hierarchies and instancing (slides 46 and 56-58): a Prototype holds the shapes of a
// group or a definition and their own accelerator, built once; an Instance places a
// prototype with a transform and guards it with a bounding volume. The scene's top-level
// accelerator sees each instance as one primitive, so moving an instance rebuilds nothing
// below it, and instances nest (a prototype may hold instances).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "snell/accel/aggregate.h"
#include "snell/geometry/shape.h"
#include "snell/math/animated_transform.h"

namespace snell {

// The bounding volume an instance tests before its contents (group.bounds).
enum class BoundsKind { kNone = 0, kSphere, kAabb, kObb, kSlabs };
constexpr int kBoundsKinds = 5;
const char* bounds_kind_name(BoundsKind k);

// Tests and rejections per kind, counted per thread; `bounds_stats_total` sums them.
struct BoundsStats {
    std::array<uint64_t, kBoundsKinds> tests{}, rejections{};
};
BoundsStats bounds_stats_total();
void bounds_stats_reset();

class Prototype {
  public:
    // Takes the shapes (ids are set to their index here).
    explicit Prototype(std::vector<std::unique_ptr<Shape>> shapes);
    // Builds the named accelerator over the shapes (Scene::prepare does, once).
    bool build(const std::string& accelerator);
    const Aggregate& aggregate() const { return *aggregate_; }
    const std::vector<const Shape*>& shapes() const { return ptrs_; }
    const Bounds3& bounds() const { return bounds_; }  // in the prototype's own frame
    bool bounded() const { return bounded_; }
    uint64_t triangle_count() const { return triangles_; }
    // Levels of instances a hit through an instance of this prototype records: one
    // for the instance, plus the deepest instance inside.
    int levels() const { return levels_; }
    // Corners of every primitive's box: what bounding spheres and slabs enclose.
    const std::vector<Point3>& hull() const { return hull_; }

  private:
    std::vector<std::unique_ptr<Shape>> shapes_;
    std::vector<const Shape*> ptrs_;
    std::unique_ptr<Aggregate> aggregate_;
    Bounds3 bounds_;
    bool bounded_ = true;
    uint64_t triangles_ = 0;
    int levels_ = 1;
    std::vector<Point3> hull_;
};

class Instance final : public Shape {
  public:
    Instance(std::shared_ptr<const Prototype> proto, const Transform& world_from_local,
             BoundsKind kind);
    const char* type_name() const override { return "instance"; }
    Bounds3 bounds(uint32_t) const override { return world_bounds_; }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    uint64_t triangle_count() const override { return proto_->triangle_count(); }
    const Prototype& prototype() const { return *proto_; }
    const Transform& world_from_local() const { return world_from_local_; }
    int instance_levels() const override { return proto_->levels(); }

  private:
    // The bounding-volume test of this instance's kind, counted.
    bool enter(const Ray& world, const Ray& local, Real tmin, Real tmax) const;

    std::shared_ptr<const Prototype> proto_;
    Transform world_from_local_, local_from_world_;
    BoundsKind kind_;
    Bounds3 world_bounds_;
    Point3 sphere_center_;
    Real sphere_radius_ = 0;
    std::array<Real, 7> slab_lo_{}, slab_hi_{};
};

// A prototype placed by a transform that moves over the shutter interval (motion blur):
// each ray sees it where it is at the ray's time. The accelerator above holds the box of
// everywhere it goes.
class MovingInstance final : public Shape {
  public:
    MovingInstance(std::shared_ptr<const Prototype> proto, const Transform& parent,
                   AnimatedTransform motion);
    const char* type_name() const override { return "moving instance"; }
    Bounds3 bounds(uint32_t) const override { return world_bounds_; }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    uint64_t triangle_count() const override { return proto_->triangle_count(); }
    int instance_levels() const override { return proto_->levels(); }
    const Prototype& prototype() const { return *proto_; }
    // The prototype's placement at time t.
    Transform world_from_local(Real t) const { return parent_ * motion_.at(t); }

  private:
    std::shared_ptr<const Prototype> proto_;
    Transform parent_;
    AnimatedTransform motion_;
    Bounds3 world_bounds_;
};

}  // namespace snell
