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
    isect->interior = interior;
    isect->error = kOffsetScale * (max_abs_component(isect->point) + extent_);
}

std::optional<ShapeSample> Shape::sample_toward(uint32_t prim, const Point3& ref,
                                                Point2 u) const {
    auto s = sample_area(prim, u);
    if (!s) return std::nullopt;
    Vector3 d = s->isect.point - ref;
    Real d2 = length_squared(d);
    if (d2 == 0) return std::nullopt;
    Real cos = absdot(s->isect.geometric_normal, d) / std::sqrt(d2);
    if (cos == 0) return std::nullopt;
    s->pdf *= d2 / cos;
    return s;
}

Real Shape::pdf_toward(uint32_t prim, const Point3& ref, const Vector3& wi,
                       const IsectPoint& on_shape) const {
    Real pa = pdf_area(prim, on_shape);
    if (pa == 0) return 0;
    Real d2 = length_squared(on_shape.point - ref);
    Real cos = absdot(on_shape.geometric_normal, wi) / length(wi);
    return cos > 0 ? pa * d2 / cos : 0;
}

Real TransformedShape::area_scale(const Normal3& n) const {
    const auto& m = world_from_object_.matrix().m;
    Real det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
               m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    Vector3 mtn(m[0][0] * n.x + m[1][0] * n.y + m[2][0] * n.z,
                m[0][1] * n.x + m[1][1] * n.y + m[2][1] * n.z,
                m[0][2] * n.x + m[1][2] * n.y + m[2][2] * n.z);
    return std::abs(det) / length(mtn);
}

Real TransformedShape::area(uint32_t) const {
    // E[1 / pdf] over the sampling density is the area, for any density: a fixed
    // stratified set of samples gives it exactly for similarity maps and closely for
    // the rest.
    if (object_area() == 0) return 0;
    Real sum = 0;
    int n = 0;
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
            auto s = sample_area(0, {(i + 0.5) / 8, (j + 0.5) / 8});
            if (!s) continue;
            sum += 1 / s->pdf;
            ++n;
        }
    return n ? sum / n : 0;
}

std::optional<ShapeSample> TransformedShape::sample_area(uint32_t, Point2 u) const {
    Point3 p;
    Normal3 n;
    Point2 uv;
    if (object_area() == 0 || !sample_object(u, &p, &n, &uv)) return std::nullopt;
    ShapeSample s;
    ShapeHit hit;
    hit.prim = 0;
    finish(Ray(), hit, p, n, &s.isect);
    s.isect.uv = uv;
    s.pdf = 1 / (object_area() * area_scale(s.isect.geometric_normal));
    return s;
}

Real TransformedShape::pdf_area(uint32_t, const IsectPoint& on_shape) const {
    if (object_area() == 0) return 0;
    return 1 / (object_area() * area_scale(on_shape.geometric_normal));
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
