#include "snell/accel/exhaustive.h"

namespace snell {

PrimitiveSet::PrimitiveSet(const std::vector<const Shape*>& s) : shapes(s) {
    size_t total = 0;
    for (const Shape* shape : shapes)
        if (shape) total += shape->primitive_count();
    bounded.reserve(total);
    bounds.reserve(total);
    for (const Shape* shape : shapes) {
        if (!shape) continue;  // a table may leave slots empty (CSG children)
        uint32_t n = shape->primitive_count();
        for (uint32_t i = 0; i < n; ++i) {
            FlatPrim p{};
            p.shape = shape->id;
            p.prim = i;
            Point3 v[3];
            if (shape->triangle(i, v)) {
                p.is_triangle = 1;
                for (int a = 0; a < 3; ++a) {
                    p.v0[a] = static_cast<float>(v[0][a]);
                    p.v1[a] = static_cast<float>(v[1][a]);
                    p.v2[a] = static_cast<float>(v[2][a]);
                }
            }
            Bounds3 b = shape->bounds(i);
            if (b.is_finite()) {
                bounded.push_back(p);
                bounds.push_back(b);
            } else {
                unbounded.push_back(p);
            }
        }
    }
}

Exhaustive::Exhaustive(const std::vector<const Shape*>& shapes) : shapes_(shapes) {
    PrimitiveSet set(shapes);
    prims_ = std::move(set.bounded);
    prims_.insert(prims_.end(), set.unbounded.begin(), set.unbounded.end());
}

bool Exhaustive::intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    RayContext rc(ray);
    return test_primitives<false>(shapes_, prims_.data(), prims_.size(), rc, tmin, &tmax,
                                  hit);
}

bool Exhaustive::occluded(const Ray& ray, Real tmin, Real tmax) const {
    RayContext rc(ray);
    ShapeHit h;
    return test_primitives<true>(shapes_, prims_.data(), prims_.size(), rc, tmin, &tmax,
                                 &h);
}

}  // namespace snell
