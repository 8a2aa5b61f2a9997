#include "snell/geometry/box.h"

#include <cmath>

namespace snell {

// Slab test that remembers which face each bound came from; hit.u holds the face
// (axis * 2 + side).
bool Box::intersect(const Ray& world_ray, uint32_t, Real tmin, Real tmax,
                    ShapeHit* hit) const {
    Ray r = object_from_world_(world_ray);
    Real t0 = -kInfinity, t1 = kInfinity;
    int f0 = -1, f1 = -1;
    for (int a = 0; a < 3; ++a) {
        Real d = r.direction[a], o = r.origin[a];
        if (d == 0) {
            if (o < box_.lo[a] || o > box_.hi[a]) return false;
            continue;
        }
        Real inv = 1 / d;
        Real tn = (box_.lo[a] - o) * inv, tf = (box_.hi[a] - o) * inv;
        int fn = a * 2, ff = a * 2 + 1;
        if (tn > tf) std::swap(tn, tf), std::swap(fn, ff);
        if (tn > t0) t0 = tn, f0 = fn;
        if (tf < t1) t1 = tf, f1 = ff;
    }
    if (t0 > t1) return false;
    if (t0 > tmin && t0 < tmax && f0 >= 0) {
        hit->t = t0;
        hit->u = f0;
    } else if (t1 > tmin && t1 < tmax && f1 >= 0) {
        hit->t = t1;
        hit->u = f1;
    } else {
        return false;
    }
    return true;
}

void Box::fill(const Ray& world_ray, const ShapeHit& hit, IsectPoint* isect) const {
    Ray r = object_from_world_(world_ray);
    int face = static_cast<int>(hit.u), axis = face / 2, side = face % 2;
    Point3 p = r.at(hit.t);
    p[axis] = box_[side][axis];  // exactly on the face
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a], box_.lo[a], box_.hi[a]);
    Normal3 n;
    (axis == 0 ? n.x : axis == 1 ? n.y : n.z) = side ? 1 : -1;
    finish(world_ray, hit, p, n, isect);
    int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    Vector3 d = box_.diagonal();
    isect->uv = {(p[a1] - box_.lo[a1]) / d[a1], (p[a2] - box_.lo[a2]) / d[a2]};
    Vector3 du, dv;
    du[a1] = d[a1];
    dv[a2] = d[a2];
    isect->dpdu = world_from_object_(du);
    isect->dpdv = world_from_object_(dv);
}

bool Box::sample_object(Point2 u, Point3* p, Normal3* n, Point2* uv) const {
    // A face in proportion to its area (opposite faces alike), then a point on it.
    Vector3 d = box_.diagonal();
    Real a[3] = {d.y * d.z, d.z * d.x, d.x * d.y};
    Real t = u.x * (a[0] + a[1] + a[2]) * 2;
    int face = 0;
    for (; face < 5 && t >= a[face / 2]; ++face) t -= a[face / 2];
    Real ux = std::min(t / a[face / 2], 1.0);
    int axis = face / 2, side = face % 2;
    int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    Point3 q;
    q[axis] = box_[side][axis];
    q[a1] = box_.lo[a1] + ux * d[a1];
    q[a2] = box_.lo[a2] + u.y * d[a2];
    *p = q;
    Normal3 nn;
    (axis == 0 ? nn.x : axis == 1 ? nn.y : nn.z) = side ? 1 : -1;
    *n = nn;
    *uv = {ux, u.y};
    return true;
}

}  // namespace snell
