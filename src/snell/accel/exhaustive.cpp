#include "snell/accel/exhaustive.h"

namespace snell {

void collect_primitives(const std::vector<const Shape*>& shapes,
                        std::vector<PrimRef>* bounded, std::vector<Bounds3>* bounds,
                        std::vector<PrimRef>* unbounded) {
    for (const Shape* s : shapes) {
        uint32_t n = s->primitive_count();
        for (uint32_t i = 0; i < n; ++i) {
            Bounds3 b = s->bounds(i);
            if (b.is_finite()) {
                bounded->push_back({s->id, i});
                if (bounds) bounds->push_back(b);
            } else {
                unbounded->push_back({s->id, i});
            }
        }
    }
}

Exhaustive::Exhaustive(const std::vector<const Shape*>& shapes) : shapes_(shapes) {
    collect_primitives(shapes_, &refs_, nullptr, &refs_);
}

bool Exhaustive::intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    bool found = false;
    for (const PrimRef& r : refs_) {
        ShapeHit h;
        if (test_primitive(shapes_, r, ray, tmin, tmax, &h)) {
            tmax = h.t;
            *hit = h;
            found = true;
        }
    }
    return found;
}

bool Exhaustive::occluded(const Ray& ray, Real tmin, Real tmax) const {
    ShapeHit h;
    for (const PrimRef& r : refs_)
        if (test_primitive(shapes_, r, ray, tmin, tmax, &h)) return true;
    return false;
}

}  // namespace snell
