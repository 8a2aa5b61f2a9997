#include "snell/geometry/plane.h"

#include <cmath>

namespace snell {

Plane::Plane(const Transform& world_from_object, const Point3& point,
             const Normal3& normal)
    : object_from_world_(world_from_object.inverse()),
      point_obj_(point),
      point_(world_from_object(point)),
      normal_obj_(normalize(normal)),
      normal_(normalize(world_from_object(normal))) {
    Vector3 n(normal_obj_);
    if (std::abs(n.y) > 0.999) {
        tu_ = {1, 0, 0};
    } else {
        tu_ = normalize(cross({0, 1, 0}, n));
    }
    tv_ = cross(n, tu_);
    dpdu_ = world_from_object(tu_);
    dpdv_ = world_from_object(tv_);
}

Bounds3 Plane::bounds(uint32_t) const {
    // Axis-aligned planes have flat, finite-in-one-axis bounds; others fill space.
    Bounds3 b({-kInfinity, -kInfinity, -kInfinity}, {kInfinity, kInfinity, kInfinity});
    for (int a = 0; a < 3; ++a)
        if (std::abs(normal_[a]) == 1) {
            Point3 lo = b.lo, hi = b.hi;
            lo[a] = hi[a] = point_[a];
            return {lo, hi};
        }
    return b;
}

bool Plane::intersect(const Ray& ray, uint32_t, Real tmin, Real tmax,
                      ShapeHit* hit) const {
    Real denom = dot(ray.direction, normal_);
    if (denom == 0) return false;
    Real t = dot(point_ - ray.origin, normal_) / denom;
    if (!(t > tmin && t < tmax)) return false;
    hit->t = t;
    return true;
}

void Plane::fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const {
    Point3 p = ray.at(hit.t);
    p = p - Vector3(normal_) * dot(p - point_, normal_);  // back onto the plane
    isect->t = hit.t;
    isect->point = p;
    isect->normal = isect->geometric_normal = normal_;
    isect->object_point = object_from_world_(p);
    Vector3 d = isect->object_point - point_obj_;
    isect->uv = {dot(d, tu_), dot(d, tv_)};
    isect->dpdu = dpdu_;
    isect->dpdv = dpdv_;
    isect->shape = id;
    isect->object_key = id;
    isect->prim = 0;
    isect->material = material;
    isect->interior = interior;
    isect->error = kOffsetScale * max_abs_component(p);
}

}  // namespace snell
