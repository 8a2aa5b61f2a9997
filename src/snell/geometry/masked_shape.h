// A cut-out of any shape (pbrt-v4's alpha on a sphere or disk, a glTF or YAML alpha on
// an analytic shape): the shape, with each hit it reports asked of a mask, and the ray
// searched on past the hits that are cut away. Meshes test their masks themselves, per
// triangle; this wraps the others.
#pragma once

#include <memory>

#include "snell/geometry/shape.h"

namespace snell {

class MaskedShape final : public Shape {
  public:
    MaskedShape(std::unique_ptr<Shape> inner, const SurfaceMask* mask);
    const char* type_name() const override { return inner_->type_name(); }
    uint32_t primitive_count() const override { return inner_->primitive_count(); }
    Bounds3 bounds(uint32_t prim) const override { return inner_->bounds(prim); }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool flat() const override { return inner_->flat(); }
    // With holes, not a solid: it bounds nothing.
    bool closed() const override { return false; }

    Real area(uint32_t prim) const override { return inner_->area(prim); }
    std::optional<ShapeSample> sample_area(uint32_t prim, Point2 u) const override;
    Real pdf_area(uint32_t prim, const IsectPoint& on_shape) const override {
        return inner_->pdf_area(prim, on_shape);
    }
    std::optional<ShapeSample> sample_toward(uint32_t prim, const Point3& ref,
                                             Point2 u) const override;
    Real pdf_toward(uint32_t prim, const Point3& ref, const Vector3& wi,
                    const IsectPoint& on_shape) const override {
        return inner_->pdf_toward(prim, ref, wi, on_shape);
    }

  private:
    // The record's references to the shape (its table index, material, medium) are
    // this wrapper's, which the scene knows, not the inner shape's.
    void own(IsectPoint* isect) const;
    std::unique_ptr<Shape> inner_;
    const SurfaceMask* mask_;
};

}  // namespace snell
