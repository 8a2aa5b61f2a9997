#include "snell/geometry/blob.h"

#include <algorithm>
#include <cmath>

#include "snell/math/polynomial.h"

namespace snell {

Blob::Blob(const Transform& world_from_object, std::vector<BlobElement> elements,
           Real threshold)
    : TransformedShape(world_from_object),
      elements_(std::move(elements)),
      threshold_(threshold) {
    std::vector<Bounds3> boxes;
    for (const BlobElement& e : elements_) {
        Vector3 r(e.radius, e.radius, e.radius);
        boxes.emplace_back(e.center - r, e.center + r);
        // Only positive elements can raise the field above a positive threshold.
        if (e.strength > 0) bounds_.extend(boxes.back());
    }
    if (bounds_.empty()) bounds_ = Bounds3(Point3(0, 0, 0));
    tree_ = BoxTree(std::move(boxes));
    init_extent();
}

Real Blob::field(const Point3& p) const {
    Real f = 0;
    for (const BlobElement& e : elements_) {
        Real q = length_squared(p - e.center) / (e.radius * e.radius);
        if (q < 1) f += e.strength * (1 - q) * (1 - q);
    }
    return f;
}

int Blob::roots(const Ray& world_ray, Real tmin, Real tmax, bool first,
                std::vector<Real>* out) const {
    Ray r = object_from_world_(world_ray);
    Vector3 inv(1 / r.direction.x, 1 / r.direction.y, 1 / r.direction.z);
    int neg[3] = {inv.x < 0, inv.y < 0, inv.z < 0};
    Real t_enter;
    if (!intersect_bounds(bounds_, r.origin, inv, neg, tmin, tmax, &t_enter)) return 0;
    // Conditioning: polynomials in s = t - shift, the origin moved to the box.
    Real shift = std::isfinite(t_enter) ? t_enter : 0;
    Point3 o = r.at(shift);
    const Vector3& d = r.direction;
    Real a = dot(d, d);
    struct Event {
        Real s;
        Real c[5];  // added at s (entering the element's sphere), subtracted when leaving
    };
    // Scratch kept per thread: no allocation per ray once warm (blobs do not nest).
    thread_local std::vector<uint32_t> ids;
    thread_local std::vector<Event> events;
    ids.clear();
    events.clear();
    Ray local(o, d);
    tree_.query(local, -kInfinity, kInfinity, &ids);
    for (uint32_t i : ids) {
        const BlobElement& e = elements_[i];
        Vector3 f = o - e.center;
        Real b = 2 * dot(f, d), c0 = dot(f, f), R2 = e.radius * e.radius;
        Real s0, s1;
        if (!solve_quadratic(a, b, c0 - R2, &s0, &s1) || s0 == s1) continue;
        // u(s) = 1 - q(s) / R^2 = alpha + beta s + gamma s^2; the field is strength *
        // u^2.
        Real alpha = 1 - c0 / R2, beta = -b / R2, gamma = -a / R2, k = e.strength;
        Event in{s0,
                 {k * alpha * alpha, k * 2 * alpha * beta,
                  k * (beta * beta + 2 * alpha * gamma), k * 2 * beta * gamma,
                  k * gamma * gamma}};
        Event leave = in;
        leave.s = s1;
        for (Real& x : leave.c) x = -x;
        events.push_back(in);
        events.push_back(leave);
    }
    std::sort(events.begin(), events.end(),
              [](const Event& x, const Event& y) { return x.s < y.s; });
    Real sum[5] = {-threshold_, 0, 0, 0, 0};
    Real lo = tmin - shift, hi = tmax - shift;
    int count = 0;
    for (size_t i = 0; i + 1 < events.size(); ++i) {
        for (int k = 0; k < 5; ++k) sum[k] += events[i].c[k];
        Real a0 = std::max(events[i].s, lo), a1 = std::min(events[i + 1].s, hi);
        if (!(a0 < a1)) continue;
        // A root exactly at a piece's end belongs to the piece that starts there.
        Real pad = 1e-12 * (std::abs(a0) + std::abs(a1));
        Real rs[4];
        int n = poly_roots(sum, 4, a0 - pad, a1 + pad, rs);
        for (int k = 0; k < n; ++k) {
            if (rs[k] < a0 - pad || rs[k] > a1 + pad) continue;
            Real t = rs[k] + shift;
            if (!(t > tmin && t < tmax)) continue;
            if (!out->empty() && t <= out->back()) continue;  // same root from two pieces
            out->push_back(t);
            ++count;
            if (first) return count;
        }
    }
    return count;
}

bool Blob::intersect(const Ray& ray, uint32_t, Real tmin, Real tmax,
                     ShapeHit* hit) const {
    std::vector<Real> ts;
    if (roots(ray, tmin, tmax, true, &ts) == 0) return false;
    hit->t = ts[0];
    hit->u = hit->v = 0;
    return true;
}

void Blob::surface_points(const Ray& ray, std::vector<ShapeHit>* out) const {
    std::vector<Real> ts;
    roots(ray, -kInfinity, kInfinity, false, &ts);
    for (Real t : ts) {
        ShapeHit h;
        h.t = t;
        out->push_back(h);
    }
}

void Blob::fill(const Ray& world_ray, const ShapeHit& hit, IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    Point3 p = r.at(hit.t);
    // Outward normal: against the field's gradient, sum of strength * u * (p - c) / R^2.
    Vector3 g(0, 0, 0);
    for (const BlobElement& e : elements_) {
        Real R2 = e.radius * e.radius;
        Vector3 f = p - e.center;
        Real q = dot(f, f) / R2;
        if (q < 1) g += f * (e.strength * (1 - q) / R2);
    }
    Normal3 n = length_squared(g) > 0 ? Normal3(normalize(g)) : Normal3(0, 1, 0);
    finish(world_ray, hit, p, n, isect);
    Vector3 dir = length_squared(g) > 0 ? normalize(g) : Vector3(0, 1, 0);
    Real phi = std::atan2(-dir.z, dir.x);
    if (phi < 0) phi += 2 * kPi;
    isect->uv = {phi / (2 * kPi),
                 1 - std::acos(std::clamp(dir.y, Real(-1), Real(1))) / kPi};
}

}  // namespace snell
