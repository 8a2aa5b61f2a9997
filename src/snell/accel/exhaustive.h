#pragma once

#include "snell/accel/aggregate.h"

namespace snell {

// `none`: every primitive tested for every ray (the chapter's findClosestIntersection),
// the reference the others must match.
class Exhaustive final : public Aggregate {
  public:
    explicit Exhaustive(const std::vector<const Shape*>& shapes);
    bool intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const override;
    bool occluded(const Ray& ray, Real tmin, Real tmax) const override;
    size_t memory_bytes() const override { return prims_.size() * sizeof(FlatPrim); }

  private:
    std::vector<const Shape*> shapes_;
    HugeVector<FlatPrim> prims_;
};

}  // namespace snell
