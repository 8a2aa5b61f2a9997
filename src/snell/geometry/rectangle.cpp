#include "snell/geometry/rectangle.h"

#include <cmath>

namespace snell {

Rectangle::Rectangle(const Transform& world_from_object, const Point3& corner,
                     const Vector3& u, const Vector3& v)
    : object_from_world_(world_from_object.inverse()),
      corner_(world_from_object(corner)),
      u_(world_from_object(u)),
      v_(world_from_object(v)) {
    Vector3 n = cross(u_, v_);
    area_ = length(n);
    n = n / area_;
    n_ = Normal3(n);
    Vector3 a = cross(v_, n), b = cross(n, u_);
    du_ = a / dot(u_, a);
    dv_ = b / dot(v_, b);
    extent_ = length(u_) + length(v_);
}

Bounds3 Rectangle::bounds(uint32_t) const {
    Bounds3 b(corner_);
    b.extend(corner_ + u_);
    b.extend(corner_ + v_);
    b.extend(corner_ + u_ + v_);
    return b;
}

bool Rectangle::intersect(const Ray& ray, uint32_t, Real tmin, Real tmax,
                          ShapeHit* hit) const {
    Real denom = dot(ray.direction, n_);
    if (denom == 0) return false;
    Real t = dot(corner_ - ray.origin, n_) / denom;
    if (!(t > tmin && t < tmax)) return false;
    Vector3 e = ray.at(t) - corner_;
    Real s = dot(e, du_), r = dot(e, dv_);
    if (!(s >= 0 && s <= 1 && r >= 0 && r <= 1)) return false;
    hit->t = t;
    hit->u = s;
    hit->v = r;
    return true;
}

void Rectangle::fill_at(Real s, Real t, IsectPoint* isect) const {
    isect->point = corner_ + u_ * s + v_ * t;
    isect->normal = isect->geometric_normal = n_;
    isect->uv = {s, t};
    isect->dpdu = u_;
    isect->dpdv = v_;
    isect->object_point = object_from_world_(isect->point);
    isect->shape = id;
    isect->object_key = id;
    isect->prim = 0;
    isect->material = material;
    isect->interior = interior;
    isect->error = kOffsetScale * (max_abs_component(isect->point) + extent_);
}

void Rectangle::fill(const Ray&, const ShapeHit& hit, IsectPoint* isect) const {
    isect->t = hit.t;
    fill_at(hit.u, hit.v, isect);
}

std::optional<ShapeSample> Rectangle::sample_area(uint32_t, Point2 u) const {
    ShapeSample s;
    fill_at(u.x, u.y, &s.isect);
    s.pdf = 1 / area_;
    return s;
}

}  // namespace snell
