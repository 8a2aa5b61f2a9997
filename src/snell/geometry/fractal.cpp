#include "snell/geometry/fractal.h"

#include <cmath>

namespace snell {
namespace {

// |z| past this counts as escaped; large, so that the distance estimate (an asymptotic
// formula) is accurate when the orbit leaves.
constexpr Real kEscape = 16;
constexpr int kMaxSteps = 4000;
// Steps of a fraction of the estimate: at finite iteration counts the estimate is a close
// but not a strict lower bound, and full steps overshoot thin parts.
constexpr Real kStepFactor = 0.6;

}  // namespace

DistanceEstimated::DistanceEstimated(const Transform& world_from_object,
                                     Real bound_radius, int iterations, Real accuracy)
    : TransformedShape(world_from_object),
      bound_radius_(bound_radius),
      iterations_(iterations),
      epsilon_(accuracy * bound_radius) {
    init_extent();
}

bool DistanceEstimated::bounding_interval(const Ray& r, Real* t0, Real* t1) const {
    // The bounding sphere: no point of the set lies outside it.
    Vector3 f(r.origin.x, r.origin.y, r.origin.z);
    Real a = dot(r.direction, r.direction), b = dot(f, r.direction);
    Real disc = b * b - a * (dot(f, f) - bound_radius_ * bound_radius_);
    if (disc < 0) return false;
    Real s = std::sqrt(disc);
    *t0 = (-b - s) / a;
    *t1 = (-b + s) / a;
    return true;
}

bool DistanceEstimated::march(const Ray& r, Real t0, Real t1, Real* t_hit) const {
    Real len = length(r.direction);  // object space: t and distance differ by this
    Real t = t0;
    for (int i = 0; i < kMaxSteps && t < t1; ++i) {
        Real d = distance(r.at(t));
        if (d < epsilon_) {
            *t_hit = t;
            return true;
        }
        t += kStepFactor * d / len;
    }
    return false;
}

bool DistanceEstimated::intersect(const Ray& world_ray, uint32_t, Real tmin, Real tmax,
                                  ShapeHit* hit) const {
    Ray r = object_from_world_(world_ray);
    Real t0, t1;
    if (!bounding_interval(r, &t0, &t1)) return false;
    t0 = std::max(tmin, t0);
    t1 = std::min(tmax, t1);
    if (!(t0 < t1)) return false;
    // A ray starting inside the set (a secondary ray leaving its surface from within)
    // first leaves it; surfaces from inside are found by the escape test.
    if (inside(r.at(t0))) {
        Real len = length(r.direction), step = epsilon_ / len;
        for (Real t = t0 + step; t < t1; t += step)
            if (!inside(r.at(t))) {
                Real lo = t - step, hi = t;
                for (int k = 0; k < 40; ++k)
                    ((inside(r.at((lo + hi) / 2))) ? lo : hi) = (lo + hi) / 2;
                if (hi <= tmin) continue;
                hit->t = hi;
                return true;
            }
        return false;
    }
    Real t;
    if (!march(r, t0, t1, &t) || !(t > tmin && t < tmax)) return false;
    hit->t = t;
    hit->u = hit->v = 0;
    return true;
}

void DistanceEstimated::surface_points(const Ray& world_ray,
                                       std::vector<ShapeHit>* out) const {
    // Alternate: march to the set, step through it to where the orbit escapes again.
    Ray r = object_from_world_(world_ray);
    Real t, t1;
    if (!bounding_interval(r, &t, &t1)) return;
    Real len = length(r.direction), step = epsilon_ / len;
    for (int guard = 0; guard < 256 && t < t1; ++guard) {
        Real th;
        if (!march(r, t, t1, &th)) return;
        ShapeHit in;
        in.t = th;
        out->push_back(in);
        Real u = th + step;
        while (u < t1 && inside(r.at(u))) u += step;
        ShapeHit leave;
        leave.t = std::min(u, t1);
        out->push_back(leave);
        t = u + step;
    }
}

void DistanceEstimated::fill(const Ray& world_ray, const ShapeHit& hit,
                             IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    Point3 p = r.at(hit.t);
    Real h = epsilon_ * 0.5;
    Vector3 g(distance(p + Vector3(h, 0, 0)) - distance(p - Vector3(h, 0, 0)),
              distance(p + Vector3(0, h, 0)) - distance(p - Vector3(0, h, 0)),
              distance(p + Vector3(0, 0, h)) - distance(p - Vector3(0, 0, h)));
    Normal3 n =
        length_squared(g) > 0 ? Normal3(normalize(g)) : Normal3(-normalize(r.direction));
    finish(world_ray, hit, p, n, isect);
    // Offsets must clear the marching tolerance, not only rounding.
    isect->error = std::max(isect->error,
                            2 * epsilon_ * length(world_from_object_(Vector3(1, 0, 0))));
    Vector3 dir = normalize(Vector3(p.x, p.y, p.z) + Vector3(1e-300, 0, 0));
    Real phi = std::atan2(-dir.z, dir.x);
    if (phi < 0) phi += 2 * kPi;
    isect->uv = {phi / (2 * kPi),
                 1 - std::acos(std::clamp(dir.y, Real(-1), Real(1))) / kPi};
}

JuliaSet::JuliaSet(const Transform& world_from_object, const Real c[4], int iterations,
                   Real slice, Real accuracy)
    : DistanceEstimated(world_from_object, 2.0, iterations, accuracy), slice_(slice) {
    for (int i = 0; i < 4; ++i) c_[i] = c[i];
}

// z <- z^2 + c and z' <- 2 z z'; d = |z| log|z| / (2 |z'|) (Hart et al. 1989). Returns
// whether the orbit escaped, with the final |z| and |z'|.
bool JuliaSet::orbit(const Point3& p, Real* r, Real* dr) const {
    Real z[4] = {p.x, p.y, p.z, slice_}, dz[4] = {1, 0, 0, 0};
    Real r2 = z[0] * z[0] + z[1] * z[1] + z[2] * z[2] + z[3] * z[3];
    bool escaped = false;
    for (int i = 0; i < iterations_ && !escaped; ++i) {
        // dz <- 2 z dz (quaternion product), z <- z^2 + c
        Real nd[4] = {2 * (z[0] * dz[0] - z[1] * dz[1] - z[2] * dz[2] - z[3] * dz[3]),
                      2 * (z[0] * dz[1] + z[1] * dz[0] + z[2] * dz[3] - z[3] * dz[2]),
                      2 * (z[0] * dz[2] - z[1] * dz[3] + z[2] * dz[0] + z[3] * dz[1]),
                      2 * (z[0] * dz[3] + z[1] * dz[2] - z[2] * dz[1] + z[3] * dz[0])};
        Real nz[4] = {z[0] * z[0] - z[1] * z[1] - z[2] * z[2] - z[3] * z[3] + c_[0],
                      2 * z[0] * z[1] + c_[1], 2 * z[0] * z[2] + c_[2],
                      2 * z[0] * z[3] + c_[3]};
        for (int k = 0; k < 4; ++k) z[k] = nz[k], dz[k] = nd[k];
        r2 = z[0] * z[0] + z[1] * z[1] + z[2] * z[2] + z[3] * z[3];
        escaped = r2 > kEscape * kEscape;
    }
    *r = std::sqrt(r2);
    *dr = std::sqrt(dz[0] * dz[0] + dz[1] * dz[1] + dz[2] * dz[2] + dz[3] * dz[3]);
    return escaped;
}

Real JuliaSet::distance(const Point3& p) const {
    Real r, dr;
    // An orbit that did not escape is inside: exactly what inside() says.
    if (!orbit(p, &r, &dr) || dr == 0) return 0;
    return 0.5 * r * std::log(r) / dr;
}

bool JuliaSet::inside(const Point3& p) const {
    Real r, dr;
    return !orbit(p, &r, &dr);
}

Mandelbulb::Mandelbulb(const Transform& world_from_object, Real power, int iterations,
                       Real accuracy)
    : DistanceEstimated(world_from_object, 1.25, iterations, accuracy), power_(power) {}

// z <- z^power + p in spherical coordinates, dr <- power r^(power-1) dr + 1; returns
// whether the orbit escaped, with the final r and dr.
bool Mandelbulb::orbit(const Point3& p, Real* r_out, Real* dr_out) const {
    Vector3 z(p.x, p.y, p.z), c(p.x, p.y, p.z);
    Real dr = 1;
    for (int i = 0; i < iterations_; ++i) {
        Real r = length(z);
        if (r > kEscape) {
            *r_out = r;
            *dr_out = dr;
            return true;
        }
        Real theta =
            std::acos(std::clamp(z.z / std::max(r, Real(1e-300)), Real(-1), Real(1)));
        Real phi = std::atan2(z.y, z.x);
        dr = std::pow(r, power_ - 1) * power_ * dr + 1;
        Real zr = std::pow(r, power_);
        theta *= power_;
        phi *= power_;
        z = Vector3(std::sin(theta) * std::cos(phi), std::sin(phi) * std::sin(theta),
                    std::cos(theta)) *
                zr +
            c;
    }
    *r_out = length(z);
    *dr_out = dr;
    return *r_out > kEscape;
}

// d = 0.5 log(r) r / dr.
Real Mandelbulb::distance(const Point3& p) const {
    Real r, dr;
    if (!orbit(p, &r, &dr)) return 0;  // inside, as inside() says
    return 0.5 * std::log(r) * r / dr;
}

bool Mandelbulb::inside(const Point3& p) const {
    Real r, dr;
    return !orbit(p, &r, &dr);
}

}  // namespace snell
