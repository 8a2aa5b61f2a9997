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
}

}  // namespace snell
