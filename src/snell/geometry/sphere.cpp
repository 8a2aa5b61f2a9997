#include "snell/geometry/sphere.h"

#include <algorithm>
#include <cmath>

#include "snell/sampling/warp.h"

namespace snell {

Sphere::Sphere(const Transform& world_from_object, const Point3& center, Real radius,
               const SphereCut& cut)
    : TransformedShape(world_from_object),
      center_(center),
      radius_(radius),
      y_min_(std::clamp(std::min(cut.y_min, cut.y_max), -radius, radius)),
      y_max_(std::clamp(std::max(cut.y_min, cut.y_max), -radius, radius)),
      phi_max_(std::clamp(cut.phi_max, Real(0), 2 * kPi)),
      theta_low_(std::acos(std::clamp(y_min_ / radius, Real(-1), Real(1)))),
      theta_high_(std::acos(std::clamp(y_max_ / radius, Real(-1), Real(1)))),
      partial_(y_min_ > -radius || y_max_ < radius || phi_max_ < 2 * kPi) {
    init_extent();
    // A cut sphere's lights sample by area: the cone it subtends is not all sphere.
    if (partial_) return;
    const auto& m = world_from_object.matrix().m;
    Vector3 c[3];
    for (int j = 0; j < 3; ++j) c[j] = {m[0][j], m[1][j], m[2][j]};
    Real l0 = length_squared(c[0]);
    bool similar = true;
    for (int j = 0; j < 3; ++j) {
        if (std::abs(length_squared(c[j]) - l0) > 1e-12 * l0) similar = false;
        if (std::abs(dot(c[j], c[(j + 1) % 3])) > 1e-12 * l0) similar = false;
    }
    if (similar) {
        world_center_ = world_from_object(center);
        world_radius_ = radius * std::sqrt(l0);
    }
}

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
    if (partial_) {
        // The nearer crossing, unless it is cut away; then the farther one.
        for (Real t : {t0, t1}) {
            if (!(t > tmin && t < tmax) || !kept(r.at(t))) continue;
            hit->t = t;
            hit->u = hit->v = 0;
            return true;
        }
        return false;
    }
    Real t = t0 > tmin ? t0 : t1;
    if (!(t > tmin && t < tmax)) return false;
    hit->t = t;
    hit->u = hit->v = 0;
    return true;
}

bool Sphere::kept(const Point3& p) const {
    Vector3 d = p - center_;
    if (d.y < y_min_ || d.y > y_max_) return false;
    if (phi_max_ >= 2 * kPi) return true;
    Real phi = std::atan2(-d.z, d.x);
    if (phi < 0) phi += 2 * kPi;
    return phi <= phi_max_;
}

void Sphere::fill(const Ray& world_ray, const ShapeHit& hit, IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    Vector3 dir = r.at(hit.t) - center_;
    dir = normalize(dir);
    Point3 p = center_ + dir * radius_;  // re-projected onto the surface
    finish(world_ray, hit, p, Normal3(dir), isect);
    set_uv(dir, isect);
}

void Sphere::set_uv(const Vector3& dir, IsectPoint* isect) const {
    Real phi = std::atan2(-dir.z, dir.x);
    if (phi < 0) phi += 2 * kPi;
    Real theta = std::acos(std::clamp(dir.y, Real(-1), Real(1)));
    if (partial_) {
        Real range = theta_low_ - theta_high_;
        isect->uv = {phi / phi_max_, range > 0 ? (theta_low_ - theta) / range : 0};
        // As below, with phi = phi_max u and theta = theta_low - range v.
        Vector3 dpdu = Vector3(dir.z, 0, -dir.x) * (phi_max_ * radius_);
        Real st = std::sqrt(dir.x * dir.x + dir.z * dir.z);
        Vector3 dpdv;
        if (st > 0)
            dpdv = Vector3(dir.x * (dir.y / st), -st, dir.z * (dir.y / st)) *
                   (-range * radius_);
        isect->dpdu = world_from_object_(dpdu);
        isect->dpdv = world_from_object_(dpdv);
        return;
    }
    isect->uv = {phi / (2 * kPi), 1 - theta / kPi};
    // p = c + r (cos phi sin theta, cos theta, -sin phi sin theta), phi = 2 pi u,
    // theta = pi (1 - v); the derivatives written in the direction's own coordinates
    // (dir = (cos phi sin theta, cos theta, -sin phi sin theta)), without trigonometry.
    Vector3 dpdu = Vector3(dir.z, 0, -dir.x) * (2 * kPi * radius_);
    Real st = std::sqrt(dir.x * dir.x + dir.z * dir.z);
    Vector3 dpdv;
    if (st > 0) {
        Real k = dir.y / st;  // cos theta / sin theta
        dpdv = Vector3(dir.x * k, -st, dir.z * k) * (-kPi * radius_);
    }
    isect->dpdu = world_from_object_(dpdu);
    isect->dpdv = world_from_object_(dpdv);
}

bool Sphere::sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const {
    if (partial_) {
        // Archimedes: the area of a zone is proportional to its height, so a uniform
        // height and azimuth are uniform in area.
        Real y = std::min(y_min_ + u.x * (y_max_ - y_min_), y_max_) / radius_;
        Real phi = u.y * phi_max_, s = safe_sqrt(1 - y * y);
        Vector3 d(s * std::cos(phi), y, -s * std::sin(phi));
        *p = center_ + d * radius_;
        *n = Normal3(d);
        Real range = theta_low_ - theta_high_;
        Real theta = std::acos(std::clamp(y, Real(-1), Real(1)));
        *uv = {u.y, range > 0 ? (theta_low_ - theta) / range : 0};
        return true;
    }
    Vector3 d = sample_uniform_sphere(u);
    *p = center_ + d * radius_;
    *n = Normal3(d);
    Real phi = std::atan2(-d.z, d.x);
    if (phi < 0) phi += 2 * kPi;
    *uv = {phi / (2 * kPi), 1 - std::acos(std::clamp(d.y, Real(-1), Real(1))) / kPi};
    return true;
}

std::optional<ShapeSample> Sphere::sample_toward(uint32_t prim, const Point3& ref,
                                                 Point2 u) const {
    Real r = world_radius_;
    Vector3 wc = world_center_ - ref;
    Real d2 = length_squared(wc);
    // A distorted sphere, or a point inside: sample by area.
    if (r == 0 || d2 <= r * r * (1 + 1e-9)) return Shape::sample_toward(prim, ref, u);
    // The cone of directions the sphere subtends (pbrt-v4's Sphere::Sample): a
    // direction in it, then the point where it meets the sphere, found by the angle
    // alpha at the centre without intersecting.
    Real sin2_max = r * r / d2, cos_max = safe_sqrt(1 - sin2_max);
    Real one_minus_cos_max = 1 - cos_max;
    Real cos_t = (cos_max - 1) * u.x + 1, sin2_t = 1 - cos_t * cos_t;
    if (sin2_max < 0.00068523) {  // small cones: the Taylor form keeps precision
        sin2_t = sin2_max * u.x;
        cos_t = std::sqrt(1 - sin2_t);
        one_minus_cos_max = sin2_max / 2;
    }
    Real cos_a = sin2_t / std::sqrt(sin2_max) + cos_t * safe_sqrt(1 - sin2_t / sin2_max);
    Real sin_a = safe_sqrt(1 - cos_a * cos_a), phi = 2 * kPi * u.y;
    Vector3 z = normalize(world_center_ - ref), x, y;
    coordinate_system(z, &x, &y);
    // The outward normal at the sampled point faces back toward ref.
    Vector3 n = -(x * (sin_a * std::cos(phi)) + y * (sin_a * std::sin(phi)) + z * cos_a);
    ShapeSample s;
    Point3 p = world_center_ + n * r;
    // The record as fill() would make it, from the object-space point.
    Point3 po = object_from_world_(p);
    Vector3 dir = normalize(po - center_);
    ShapeHit hit;
    finish(Ray(), hit, center_ + dir * radius_, Normal3(dir), &s.isect);
    set_uv(dir, &s.isect);
    s.pdf = 1 / (2 * kPi * one_minus_cos_max);
    return s;
}

Real Sphere::pdf_toward(uint32_t prim, const Point3& ref, const Vector3& wi,
                        const IsectPoint& on_shape) const {
    Real r = world_radius_;
    Real d2 = length_squared(world_center_ - ref);
    if (r == 0 || d2 <= r * r * (1 + 1e-9))
        return Shape::pdf_toward(prim, ref, wi, on_shape);
    Real sin2_max = r * r / d2, cos_max = safe_sqrt(1 - sin2_max);
    Real one_minus_cos_max = sin2_max < 0.00068523 ? sin2_max / 2 : 1 - cos_max;
    return 1 / (2 * kPi * one_minus_cos_max);
}

}  // namespace snell
