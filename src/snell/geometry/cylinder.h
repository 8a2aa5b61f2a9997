#pragma once

#include "snell/geometry/shape.h"

namespace snell {

// Cylinder of `radius` about the y axis from y = 0 to y = height, optionally capped
// (then a closed solid). uv on the side: u = azimuth / 2pi, v = y / height.
class Cylinder final : public TransformedShape {
  public:
    Cylinder(const Transform& world_from_object, Real radius, Real height, bool capped)
        : TransformedShape(world_from_object),
          radius_(radius),
          height_(height),
          capped_(capped) {
        init_extent();
    }
    const char* type_name() const override { return "cylinder"; }
    Bounds3 object_bounds() const override {
        return {{-radius_, 0, -radius_}, {radius_, height_, radius_}};
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return capped_; }

  private:
    Real radius_, height_;
    bool capped_;
};

// Cone with its base of `radius` at y = 0 and its apex at y = height, optionally capped.
class Cone final : public TransformedShape {
  public:
    Cone(const Transform& world_from_object, Real radius, Real height, bool capped)
        : TransformedShape(world_from_object),
          radius_(radius),
          height_(height),
          capped_(capped) {
        init_extent();
    }
    const char* type_name() const override { return "cone"; }
    Bounds3 object_bounds() const override {
        return {{-radius_, 0, -radius_}, {radius_, height_, radius_}};
    }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool closed() const override { return capped_; }

  private:
    Real radius_, height_;
    bool capped_;
};

}  // namespace snell
