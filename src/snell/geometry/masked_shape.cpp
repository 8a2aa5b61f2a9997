#include "snell/geometry/masked_shape.h"

namespace snell {
namespace {

// More surface crossings than any shape this wraps has along one line (a torus has 4,
// a blob or Bezier patch a few more): past them the ray is taken to miss.
constexpr int kMaxCutAway = 64;

}  // namespace

MaskedShape::MaskedShape(std::unique_ptr<Shape> inner, const SurfaceMask* mask)
    : inner_(std::move(inner)), mask_(mask) {}

void MaskedShape::own(IsectPoint* isect) const {
    isect->shape = id;
    isect->object_key = id;
    isect->material = material;
    isect->interior = interior;
}

bool MaskedShape::intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                            ShapeHit* hit) const {
    // Each search starts past the last hit found: the shapes test t > tmin strictly,
    // and compute a crossing's t alike each time, so no hit is found twice.
    for (int i = 0; i < kMaxCutAway; ++i) {
        if (!inner_->intersect(ray, prim, tmin, tmax, hit)) return false;
        hit->prim = prim;
        IsectPoint at;
        inner_->fill(ray, *hit, &at);
        own(&at);
        if (!mask_->cut_away(at, ray)) return true;
        tmin = hit->t;
    }
    return false;
}

void MaskedShape::fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const {
    inner_->fill(ray, hit, isect);
    own(isect);
}

std::optional<ShapeSample> MaskedShape::sample_area(uint32_t prim, Point2 u) const {
    auto s = inner_->sample_area(prim, u);
    if (s) own(&s->isect);
    return s;
}

std::optional<ShapeSample> MaskedShape::sample_toward(uint32_t prim, const Point3& ref,
                                                      Point2 u) const {
    auto s = inner_->sample_toward(prim, ref, u);
    if (s) own(&s->isect);
    return s;
}

}  // namespace snell
