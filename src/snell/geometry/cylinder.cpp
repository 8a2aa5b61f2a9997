#include "snell/geometry/cylinder.h"

#include <cmath>

namespace snell {
namespace {

// Parts of a quadric of revolution, kept in ShapeHit::u.
enum Part { kSide = 0, kBottom = 1, kTop = 2 };

// Keeps the nearest candidate t in (tmin, *best).
void consider(Real t, int part, Real tmin, Real* best, int* best_part) {
    if (t > tmin && t < *best) *best = t, *best_part = part;
}

// The azimuth of p about +y, from +x toward -z, in [0, 2 pi).
Real azimuth(const Point3& p) {
    Real phi = std::atan2(-p.z, p.x);
    return phi < 0 ? phi + 2 * kPi : phi;
}

// Whether p's azimuth is kept (phi_max < 2 pi cuts the rest away).
bool in_sector(const Point3& p, Real phi_max) {
    return phi_max >= 2 * kPi || azimuth(p) <= phi_max;
}

// Caps: disks (or sectors) of `radius` at height y, tested in object space.
void cap(const Ray& r, Real y, Real radius, Real phi_max, int part, Real tmin, Real* best,
         int* bp) {
    if (r.direction.y == 0) return;
    Real t = (y - r.origin.y) / r.direction.y;
    Point3 p = r.at(t);
    if (p.x * p.x + p.z * p.z <= radius * radius && in_sector(p, phi_max))
        consider(t, part, tmin, best, bp);
}

void fill_uv(const Point3& p, Real height, int part, Real radius, Real phi_max,
             IsectPoint* isect) {
    Real phi = azimuth(p);
    if (part == kSide)
        isect->uv = {phi / phi_max, p.y / height};
    else
        isect->uv = {phi / phi_max, std::sqrt(p.x * p.x + p.z * p.z) / radius};
}

}  // namespace

bool Cylinder::intersect(const Ray& world_ray, uint32_t, Real tmin, Real tmax,
                         ShapeHit* hit) const {
    Ray r = object_from_world_(world_ray);
    const Vector3& d = r.direction;
    const Point3& o = r.origin;
    Real best = tmax;
    int part = -1;
    Real t0, t1;
    if (solve_quadratic(d.x * d.x + d.z * d.z, 2 * (o.x * d.x + o.z * d.z),
                        o.x * o.x + o.z * o.z - radius_ * radius_, &t0, &t1)) {
        for (Real t : {t0, t1}) {
            Real y = o.y + t * d.y;
            if (y >= 0 && y <= height_ && in_sector(r.at(t), phi_max_))
                consider(t, kSide, tmin, &best, &part);
        }
    }
    if (capped_) {
        cap(r, 0, radius_, phi_max_, kBottom, tmin, &best, &part);
        cap(r, height_, radius_, phi_max_, kTop, tmin, &best, &part);
    }
    if (part < 0) return false;
    hit->t = best;
    hit->u = part;
    return true;
}

void Cylinder::fill(const Ray& world_ray, const ShapeHit& hit, IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    Point3 p = r.at(hit.t);
    int part = static_cast<int>(hit.u);
    Normal3 n;
    if (part == kSide) {
        Real s = radius_ / std::sqrt(p.x * p.x + p.z * p.z);
        p.x *= s, p.z *= s;
        n = Normal3(p.x, 0, p.z);
    } else {
        p.y = part == kTop ? height_ : 0;
        n = Normal3(0, part == kTop ? 1 : -1, 0);
    }
    finish(world_ray, hit, p, n, isect);
    fill_uv(p, height_, part, radius_, phi_max_, isect);
}

Real Cylinder::object_area() const {
    Real side = phi_max_ * radius_ * height_;
    return capped_ ? side + phi_max_ * radius_ * radius_ : side;
}

bool Cylinder::sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const {
    // A part chosen in proportion to its area (u.x reused within it), then a point
    // uniform on it: the side's height and azimuth, a cap's squared radius and azimuth.
    Real side = phi_max_ * radius_ * height_;
    Real side_share = side / object_area();
    Real phi = u.y * phi_max_;
    Real c = std::cos(phi), s = std::sin(phi);
    if (u.x < side_share) {
        Real y = std::min(u.x / side_share, Real(1)) * height_;
        *p = {radius_ * c, y, -radius_ * s};
        *n = {c, 0, -s};
        *uv = {u.y, y / height_};
        return true;
    }
    Real w = (u.x - side_share) / (1 - side_share);  // in [0, 1)
    bool top = w >= 0.5;
    Real rho = radius_ * std::sqrt(std::min(top ? 2 * w - 1 : 2 * w, Real(1)));
    *p = {rho * c, top ? height_ : 0, -rho * s};
    *n = {0, top ? Real(1) : Real(-1), 0};
    *uv = {u.y, rho / radius_};
    return true;
}

// x^2 + z^2 = k^2 (h - y)^2 with k = radius / height.
bool Cone::intersect(const Ray& world_ray, uint32_t, Real tmin, Real tmax,
                     ShapeHit* hit) const {
    Ray r = object_from_world_(world_ray);
    const Vector3& d = r.direction;
    const Point3& o = r.origin;
    Real k2 = (radius_ / height_) * (radius_ / height_);
    Real hy = height_ - o.y;
    Real best = tmax;
    int part = -1;
    Real t0, t1;
    if (solve_quadratic(d.x * d.x + d.z * d.z - k2 * d.y * d.y,
                        2 * (o.x * d.x + o.z * d.z + k2 * hy * d.y),
                        o.x * o.x + o.z * o.z - k2 * hy * hy, &t0, &t1)) {
        for (Real t : {t0, t1}) {
            Real y = o.y + t * d.y;
            if (y >= 0 && y <= height_) consider(t, kSide, tmin, &best, &part);
        }
    }
    if (capped_) cap(r, 0, radius_, 2 * kPi, kBottom, tmin, &best, &part);
    if (part < 0) return false;
    hit->t = best;
    hit->u = part;
    return true;
}

void Cone::fill(const Ray& world_ray, const ShapeHit& hit, IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    Point3 p = r.at(hit.t);
    int part = static_cast<int>(hit.u);
    Normal3 n(0, -1, 0);
    if (part == kSide) {
        Real k = radius_ / height_;
        p.y = std::clamp(p.y, Real(0), height_);
        Real rr = std::sqrt(p.x * p.x + p.z * p.z);
        if (rr > 0) {
            Real s = k * (height_ - p.y) / rr;
            p.x *= s, p.z *= s;
            n = Normal3(p.x, k * k * (height_ - p.y), p.z);  // the gradient
        } else {
            n = Normal3(0, 1, 0);  // the apex
        }
        if (length_squared(n) == 0) n = Normal3(0, 1, 0);
    } else {
        p.y = 0;
    }
    finish(world_ray, hit, p, n, isect);
    fill_uv(p, height_, part, radius_, 2 * kPi, isect);
}

}  // namespace snell
