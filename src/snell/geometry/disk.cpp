#include "snell/geometry/disk.h"

#include <cmath>

namespace snell {

bool Disk::intersect(const Ray& world_ray, uint32_t, Real tmin, Real tmax,
                     ShapeHit* hit) const {
    Ray r = object_from_world_(world_ray);
    if (r.direction.y == 0) return false;
    Real t = -r.origin.y / r.direction.y;
    if (!(t > tmin && t < tmax)) return false;
    Point3 p = r.at(t);
    if (p.x * p.x + p.z * p.z > radius_ * radius_) return false;
    hit->t = t;
    return true;
}

void Disk::fill(const Ray& world_ray, const ShapeHit& hit, IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    Point3 p = r.at(hit.t);
    p.y = 0;
    finish(world_ray, hit, p, Normal3(0, 1, 0), isect);
    Real phi = std::atan2(-p.z, p.x);
    if (phi < 0) phi += 2 * kPi;
    isect->uv = {phi / (2 * kPi), std::sqrt(p.x * p.x + p.z * p.z) / radius_};
}

}  // namespace snell
