#include "snell/geometry/shape.h"

#include <cmath>

namespace snell {

void TransformedShape::finish(const Ray&, const ShapeHit& hit, const Point3& p_obj,
                              const Normal3& n_obj, IsectPoint* isect) const {
    isect->t = hit.t;
    isect->object_point = p_obj;
    isect->point = world_from_object_(p_obj);
    isect->geometric_normal = normalize(world_from_object_(n_obj));
    isect->normal = isect->geometric_normal;
    isect->shape = id;
    isect->object_key = id;
    isect->prim = hit.prim;
    isect->material = material;
    isect->error = kOffsetScale * (max_abs_component(isect->point) + extent_);
}

void Shape::surface_points(const Ray& ray, std::vector<ShapeHit>* out) const {
    Real tmin = -kInfinity;
    for (int guard = 0; guard < 64; ++guard) {
        ShapeHit h;
        if (!intersect(ray, 0, tmin, kInfinity, &h)) break;
        out->push_back(h);
        tmin = h.t;
    }
}

bool solve_quadratic(Real a, Real b, Real c, Real* t0, Real* t1) {
    if (a == 0) {
        if (b == 0) return false;
        *t0 = *t1 = -c / b;
        return true;
    }
    Real disc = b * b - 4 * a * c;
    if (disc < 0) return false;
    Real root = std::sqrt(disc);
    Real q = b < 0 ? -0.5 * (b - root) : -0.5 * (b + root);
    if (q == 0) {
        *t0 = *t1 = 0;
        return true;
    }
    *t0 = q / a;
    *t1 = c / q;
    if (*t0 > *t1) std::swap(*t0, *t1);
    return true;
}

}  // namespace snell
