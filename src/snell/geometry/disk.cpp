#include "snell/geometry/disk.h"

#include <cmath>

#include "snell/sampling/warp.h"

namespace snell {

bool Disk::intersect(const Ray& world_ray, uint32_t, Real tmin, Real tmax,
                     ShapeHit* hit) const {
    Ray r = object_from_world_(world_ray);
    if (r.direction.y == 0) return false;
    Real t = -r.origin.y / r.direction.y;
    if (!(t > tmin && t < tmax)) return false;
    Point3 p = r.at(t);
    Real rho2 = p.x * p.x + p.z * p.z;
    if (rho2 > radius_ * radius_) return false;
    if (partial_) {
        if (rho2 < inner_ * inner_) return false;
        Real phi = std::atan2(-p.z, p.x);
        if (phi < 0) phi += 2 * kPi;
        if (phi > phi_max_) return false;
    }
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
    Real rho = std::sqrt(p.x * p.x + p.z * p.z);
    isect->uv = {phi / phi_max_, v_of(rho)};
    // p = rho (cos phi, 0, -sin phi) with phi = phi_max u, rho = radius v (pbrt-v4's:
    // radius - (radius - inner) v).
    Real c = std::cos(phi), s = std::sin(phi);
    isect->dpdu = world_from_object_(Vector3(-rho * s, 0, -rho * c) * phi_max_);
    isect->dpdv = world_from_object_(Vector3(c, 0, -s) * rho_per_v());
}

bool Disk::sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const {
    if (partial_) {
        // Uniform in area: rho^2 uniform between the radii, the azimuth uniform.
        Real rho =
            std::sqrt(inner_ * inner_ + u.x * (radius_ * radius_ - inner_ * inner_));
        Real phi = u.y * phi_max_;
        *p = {rho * std::cos(phi), 0, -rho * std::sin(phi)};
        *n = {0, 1, 0};
        *uv = {u.y, v_of(rho)};
        return true;
    }
    Point2 d = sample_disk_concentric(u);
    *p = {d.x * radius_, 0, d.y * radius_};
    *n = {0, 1, 0};
    Real phi = std::atan2(-p->z, p->x);
    if (phi < 0) phi += 2 * kPi;
    *uv = {phi / (2 * kPi), v_of(std::sqrt(d.x * d.x + d.y * d.y) * radius_)};
    return true;
}

}  // namespace snell
