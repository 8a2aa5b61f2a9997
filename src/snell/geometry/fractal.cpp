#include "snell/geometry/fractal.h"

#include <cmath>

namespace snell {
namespace {

// |z| past this counts as escaped; large, so that the distance estimate (an asymptotic
// formula) is accurate when the orbit leaves.
constexpr Real kEscape = 16;
constexpr int kMaxSteps = 4000;
constexpr int kSkinSteps = 32;
constexpr int kMaxInsideSteps = 1 << 20;
// Steps of a fraction of the estimate: at finite iteration counts the estimate is a close
// but not a strict lower bound, and full steps overshoot thin parts.
constexpr Real kStepFactor = 0.6;
// ShapeHit::u of a point where the ray leaves the set (fill orients the normal by it).
constexpr Real kLeaving = 1;

}  // namespace

DistanceEstimated::DistanceEstimated(const Transform& world_from_object,
                                     Real bound_radius, int iterations, Real accuracy)
    : TransformedShape(world_from_object),
      bound_radius_(bound_radius),
      iterations_(iterations),
      // A tolerance below 1e-9 of the set's size is beyond double precision marching.
      epsilon_(std::max(accuracy, 1e-9) * bound_radius) {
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

DistanceEstimated::March DistanceEstimated::march(const Ray& r, Real t0, Real t1,
                                                  Real* t_hit) const {
    Real len = length(r.direction);  // object space: t and distance differ by this
    Real t = t0, eps_t = epsilon_ / len;
    Real d = distance(r.at(t));  // 0 exactly where the orbit stays bounded: inside
    // A ray leaving a surface point starts within the tolerance of the set, where the
    // estimate alone would stop it at once: it first steps out of that skin, a
    // tolerance at a time. Entering the set on the way means it set off inward (Hart
    // 1996: the tolerance decides both).
    for (int k = 0; k < kSkinSteps && t < t1 && d > 0 && d < 2 * epsilon_; ++k) {
        t += eps_t;
        d = distance(r.at(t));
    }
    if (d <= 0) {
        *t_hit = t;
        return March::kInside;
    }
    Real t_prev = t;
    for (int i = 0; i < kMaxSteps && t < t1; ++i) {
        if (d < epsilon_) {
            // At finite iterations the estimate is not a strict bound, and a step can
            // land inside the set: the surface is then where the orbit starts to escape
            // between the last point outside and this one.
            if (d <= 0) {
                Real lo = t_prev, hi = t;
                for (int k = 0; k < 48 && hi - lo > 0.01 * eps_t; ++k)
                    ((inside(r.at((lo + hi) / 2))) ? hi : lo) = (lo + hi) / 2;
                t = lo;
            }
            *t_hit = t;
            return March::kSurface;
        }
        t_prev = t;
        t += std::max(kStepFactor * d, epsilon_) / len;
        d = distance(r.at(t));
    }
    return March::kMiss;
}

Real DistanceEstimated::walk_out(const Ray& r, Real t, Real t1) const {
    // Through the inside, in steps that grow from the tolerance (so that a CSG solid's
    // whole interior is not crossed a tolerance at a time), then bisection back to
    // where the orbit escapes.
    Real len = length(r.direction), eps_t = epsilon_ / len, step = eps_t;
    // At most 16 tolerances, or a thousandth of the set's size where that is more: the
    // interior has no distance estimate, and a gap narrower than a step can be missed.
    Real max_step = std::max(16 * epsilon_, 1e-3 * bound_radius_) / len;
    for (int i = 0; i < kMaxInsideSteps && t < t1; ++i) {
        Real next = t + step;
        if (!inside(r.at(next))) {
            Real lo = t, hi = next;
            for (int k = 0; k < 48 && hi - lo > 0.01 * eps_t; ++k)
                ((inside(r.at((lo + hi) / 2))) ? lo : hi) = (lo + hi) / 2;
            return hi;
        }
        t = next;
        step = std::min(step * 1.25, max_step);
    }
    return t1;
}

bool DistanceEstimated::intersect(const Ray& world_ray, uint32_t, Real tmin, Real tmax,
                                  ShapeHit* hit) const {
    Ray r = object_from_world_(world_ray);
    Real t0, t1;
    if (!bounding_interval(r, &t0, &t1)) return false;
    t0 = std::max(tmin, t0);
    t1 = std::min(tmax, t1);
    if (!(t0 < t1)) return false;
    Real eps_t = epsilon_ / length(r.direction);
    Real t = t0;
    for (int guard = 0; guard < 64; ++guard) {
        Real th;
        March m = march(r, t, t1, &th);
        if (m == March::kMiss) return false;
        if (m == March::kSurface) {
            if (!(th > tmin && th < tmax)) return false;
            hit->t = th;
            hit->u = hit->v = 0;
            return true;
        }
        // Inside, from the start or a few tolerances on: the surface the ray leaves is
        // a hit (refraction and CSG find surfaces from inside this way), unless it lies
        // within a few tolerances of the start: a sheet thinner than the tolerance, or
        // the surface point the ray set off from.
        Real exit = walk_out(r, th, t1);
        if (exit >= t1) return false;
        if (exit - t0 > 4 * eps_t) {
            if (!(exit > tmin && exit < tmax)) return false;
            hit->t = exit;
            hit->u = kLeaving;
            hit->v = 0;
            return true;
        }
        t = exit;
    }
    return false;
}

void DistanceEstimated::surface_points(const Ray& world_ray,
                                       std::vector<ShapeHit>* out) const {
    // Alternate: march to the set, step through it to where the orbit escapes again.
    Ray r = object_from_world_(world_ray);
    Real t, t1;
    if (!bounding_interval(r, &t, &t1)) return;
    Real eps_t = epsilon_ / length(r.direction);
    size_t first = out->size();
    for (int guard = 0; guard < 256 && t < t1; ++guard) {
        Real th;
        March m = march(r, t, t1, &th);
        if (m == March::kMiss) return;
        Real from = th + eps_t;
        if (m == March::kInside && out->size() > first) {
            // Back in within the tolerance of the last exit: one stretch of solid.
            out->pop_back();
            from = th;
        } else {
            ShapeHit in;
            in.t = th;
            out->push_back(in);
        }
        Real u = walk_out(r, from, t1);
        ShapeHit leave;
        leave.t = std::min(u, t1);
        leave.u = kLeaving;
        out->push_back(leave);
        t = u + eps_t;
    }
}

void DistanceEstimated::fill(const Ray& world_ray, const ShapeHit& hit,
                             IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    Point3 p = r.at(hit.t);
    // The gradient of the estimate, taken a tolerance back on the side the ray came
    // from: there every sample is outside the set, where the estimate is smooth (at the
    // hit itself some samples fall inside, where it reads 0).
    bool leaving = hit.u == kLeaving;
    Vector3 d = normalize(r.direction);
    Point3 q = p + d * (leaving ? epsilon_ : -epsilon_);
    Real h = epsilon_ * 0.5;
    Vector3 g(distance(q + Vector3(h, 0, 0)) - distance(q - Vector3(h, 0, 0)),
              distance(q + Vector3(0, h, 0)) - distance(q - Vector3(0, h, 0)),
              distance(q + Vector3(0, 0, h)) - distance(q - Vector3(0, 0, h)));
    Vector3 out = leaving ? d : -d;  // the side of the surface the outside is on
    Vector3 nv = length_squared(g) > 0 ? normalize(g) : out;
    // The ray crossed from outside to inside (or back), so the outward normal faces the
    // outside end of the ray; an estimate on a fractal's rough skin can say otherwise,
    // and is then mirrored across the plane normal to the ray.
    if (dot(nv, out) <= 0) nv = nv - d * (2 * dot(nv, d));
    if (!(dot(nv, out) > 1e-6)) nv = out;
    Normal3 n(normalize(nv));
    finish(world_ray, hit, p, n, isect);
    // Rays leaving the point need only clear rounding: march() steps them out of the
    // tolerance's skin along their own line (an offset along the normal would move them
    // sideways by as much, onto another part of a surface rough at every scale).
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
