#include "snell/geometry/sphere.h"

#include <cmath>

namespace snell {

// The discriminant from the distance of the centre to the line, as in Ray Tracing Gems
// ch. 7 ("Precision improvements for ray/sphere intersection"): no cancellation when the
// sphere is small and far away.
bool Sphere::intersect(const Ray& world_ray, uint32_t, Real tmin, Real tmax,
                       ShapeHit* hit) const {
    Ray r = object_from_world_(world_ray);
    Vector3 f = r.origin - center_;
    Real a = dot(r.direction, r.direction);
    Real beta = dot(f, r.direction);
    Vector3 l = f - r.direction * (beta / a);
    Real disc = a * (radius_ * radius_ - dot(l, l));
    if (disc < 0) return false;
    Real c = dot(f, f) - radius_ * radius_;
    Real q = -beta - std::copysign(std::sqrt(disc), beta);
    Real t0 = q / a, t1 = q != 0 ? c / q : t0;
    if (t0 > t1) std::swap(t0, t1);
    Real t = t0 > tmin ? t0 : t1;
    if (!(t > tmin && t < tmax)) return false;
    hit->t = t;
    hit->u = hit->v = 0;
    return true;
}

void Sphere::fill(const Ray& world_ray, const ShapeHit& hit, IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    Vector3 dir = r.at(hit.t) - center_;
    dir = normalize(dir);
    Point3 p = center_ + dir * radius_;  // re-projected onto the surface
    finish(world_ray, hit, p, Normal3(dir), isect);
    Real phi = std::atan2(-dir.z, dir.x);
    if (phi < 0) phi += 2 * kPi;
    isect->uv = {phi / (2 * kPi),
                 1 - std::acos(std::clamp(dir.y, Real(-1), Real(1))) / kPi};
}

}  // namespace snell
