#include "snell/geometry/torus.h"

#include <cmath>

#include "snell/math/polynomial.h"

namespace snell {

bool Torus::inside(const Point3& p) const {
    Real q = std::sqrt(p.x * p.x + p.z * p.z) - major_;
    return q * q + p.y * p.y < minor_ * minor_;
}

bool Torus::intersect(const Ray& world_ray, uint32_t, Real tmin, Real tmax,
                      ShapeHit* hit) const {
    Real roots[4];
    int n = roots_on(world_ray, tmin, tmax, roots);
    if (n == 0) return false;
    hit->t = roots[0];
    hit->u = hit->v = 0;
    return true;
}

void Torus::surface_points(const Ray& ray, std::vector<ShapeHit>* out) const {
    Real roots[4];
    int n = roots_on(ray, -kInfinity, kInfinity, roots);
    for (int i = 0; i < n; ++i) {
        ShapeHit h;
        h.t = roots[i];
        out->push_back(h);
    }
}

int Torus::roots_on(const Ray& world_ray, Real tmin, Real tmax, Real* out) const {
    Ray r = object_from_world_(world_ray);
    // Only the part of the ray inside the box can hit; start the polynomial there, so
    // that its coefficients stay the size of the torus however far the origin is.
    Bounds3 box = object_bounds();
    Vector3 inv(1 / r.direction.x, 1 / r.direction.y, 1 / r.direction.z);
    int neg[3] = {inv.x < 0, inv.y < 0, inv.z < 0};
    Real t_enter;
    if (!intersect_bounds(box, r.origin, inv, neg, tmin, tmax, &t_enter)) return 0;
    Real t_exit = tmax;
    for (int a = 0; a < 3; ++a) {
        if (r.direction[a] == 0) continue;
        Real f = (box[1 - neg[a]][a] - r.origin[a]) * inv[a];
        t_exit = std::min(t_exit, f);
    }
    Real shift = std::isfinite(t_enter) ? t_enter : 0;
    Point3 o = r.at(shift);
    const Vector3& d = r.direction;
    // (|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + z^2) = 0 along p = o + s d.
    Real R2 = major_ * major_, r2 = minor_ * minor_;
    Real dd = dot(d, d), od = dot(Vector3(o.x, o.y, o.z), d);
    Real oo = o.x * o.x + o.y * o.y + o.z * o.z, k = oo + R2 - r2;
    Real c[5];
    c[4] = dd * dd;
    c[3] = 4 * dd * od;
    c[2] = 4 * od * od + 2 * dd * k - 4 * R2 * (d.x * d.x + d.z * d.z);
    c[1] = 4 * od * k - 8 * R2 * (o.x * d.x + o.z * d.z);
    c[0] = k * k - 4 * R2 * (o.x * o.x + o.z * o.z);
    // From the box's entry to its exit (a little beyond both, for rounding).
    Real lo = -1e-9 * (std::abs(shift) + minor_);
    Real hi = std::min(tmax, t_exit + 1e-9 * (std::abs(t_exit) + minor_)) - shift;
    Real roots[4];
    int n = poly_roots(c, 4, lo, hi, roots), count = 0;
    for (int i = 0; i < n; ++i) {
        Real t = roots[i] + shift;
        if (t > tmin && t < tmax) out[count++] = t;
    }
    return count;
}

void Torus::fill(const Ray& world_ray, const ShapeHit& hit, IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    Point3 p = r.at(hit.t);
    // Back onto the surface: the nearest point of the tube around its centre circle.
    Real rho = std::sqrt(p.x * p.x + p.z * p.z);
    Point3 centre = rho > 0 ? Point3(p.x * major_ / rho, 0, p.z * major_ / rho)
                            : Point3(major_, 0, 0);
    Vector3 out = p - centre;
    Real len = length(out);
    Vector3 n = len > 0 ? out / len : Vector3(0, 1, 0);
    p = centre + n * minor_;
    finish(world_ray, hit, p, Normal3(n), isect);
    Real phi = std::atan2(-p.z, p.x);
    if (phi < 0) phi += 2 * kPi;
    Real theta = std::atan2(p.y, rho - major_);
    if (theta < 0) theta += 2 * kPi;
    isect->uv = {phi / (2 * kPi), theta / (2 * kPi)};
}

}  // namespace snell
