#include "snell/geometry/bezier_patch.h"

#include <cmath>

namespace snell {
namespace {

// Cubic Bernstein basis and its derivative at t.
void bernstein(Real t, Real b[4], Real db[4]) {
    Real s = 1 - t;
    b[0] = s * s * s, b[1] = 3 * t * s * s, b[2] = 3 * t * t * s, b[3] = t * t * t;
    db[0] = -3 * s * s, db[1] = 3 * s * s - 6 * t * s, db[2] = 6 * t * s - 3 * t * t,
    db[3] = 3 * t * t;
}

// The control points of the cubic curve c restricted to [a, b] (blossoming).
std::array<Point3, 4> restrict_curve(const std::array<Point3, 4>& c, Real a, Real b) {
    auto blossom = [&](Real t0, Real t1, Real t2) {
        Real ts[3] = {t0, t1, t2};
        std::array<Point3, 4> p = c;
        for (int level = 0; level < 3; ++level)
            for (int i = 0; i < 3 - level; ++i)
                p[i] = Point3(Vector3(p[i].x, p[i].y, p[i].z) * (1 - ts[level]) +
                              Vector3(p[i + 1].x, p[i + 1].y, p[i + 1].z) * ts[level]);
        return p[0];
    };
    return {blossom(a, a, a), blossom(a, a, b), blossom(a, b, b), blossom(b, b, b)};
}

}  // namespace

BezierPatches::BezierPatches(const Transform& world_from_object,
                             const std::vector<BezierNet>& patches, int split)
    : object_from_world_(world_from_object.inverse()) {
    Bounds3 all;
    for (const BezierNet& net : patches) {
        BezierNet w;
        for (int i = 0; i < 16; ++i) w[i] = world_from_object(net[i]);
        patches_.push_back(w);
        uint32_t k = static_cast<uint32_t>(patches_.size() - 1);
        for (int a = 0; a < split; ++a)
            for (int b = 0; b < split; ++b) {
                Real u0 = Real(b) / split, u1 = Real(b + 1) / split;
                Real v0 = Real(a) / split, v1 = Real(a + 1) / split;
                // The sub-patch's net: rows restricted in u, then columns in v.
                std::array<std::array<Point3, 4>, 4> rows;
                for (int i = 0; i < 4; ++i)
                    rows[i] = restrict_curve(
                        {w[4 * i], w[4 * i + 1], w[4 * i + 2], w[4 * i + 3]}, u0, u1);
                Bounds3 box;
                for (int j = 0; j < 4; ++j) {
                    auto col = restrict_curve(
                        {rows[0][j], rows[1][j], rows[2][j], rows[3][j]}, v0, v1);
                    for (const Point3& p : col) box.extend(p);
                }
                // Pad flat boxes a little: Newton's roots may sit on a face.
                Real pad = 1e-9 * (box.max_abs() + length(box.diagonal()));
                box.lo = box.lo - Vector3(pad, pad, pad);
                box.hi = box.hi + Vector3(pad, pad, pad);
                leaves_.push_back({box, k, u0, u1, v0, v1});
                all.extend(box);
            }
    }
    extent_ = all.empty() ? 0 : length(all.diagonal());
}

Point3 BezierPatches::eval(size_t k, Real u, Real v, Vector3* su, Vector3* sv) const {
    Real bu[4], dbu[4], bv[4], dbv[4];
    bernstein(u, bu, dbu);
    bernstein(v, bv, dbv);
    Vector3 p(0, 0, 0), pu(0, 0, 0), pv(0, 0, 0);
    const BezierNet& n = patches_[k];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            Vector3 c(n[4 * i + j].x, n[4 * i + j].y, n[4 * i + j].z);
            p += c * (bv[i] * bu[j]);
            pu += c * (bv[i] * dbu[j]);
            pv += c * (dbv[i] * bu[j]);
        }
    if (su) *su = pu;
    if (sv) *sv = pv;
    return Point3(p);
}

bool BezierPatches::intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                              ShapeHit* hit) const {
    const Leaf& leaf = leaves_[prim];
    // Two planes whose intersection is the ray: n1 . p + d1 = 0 and n2 . p + d2 = 0.
    Vector3 n1, n2;
    coordinate_system(normalize(ray.direction), &n1, &n2);
    Vector3 o(ray.origin.x, ray.origin.y, ray.origin.z);
    Real d1 = -dot(n1, o), d2 = -dot(n2, o);
    Real du = leaf.u1 - leaf.u0, dv = leaf.v1 - leaf.v0;
    Real tol = 1e-12 * (extent_ + max_abs_component(o));
    // Starts: the centre, then a 3 x 3 grid over the sub-patch.
    const Real starts[10][2] = {
        {0.5, 0.5},    {1. / 6, 1. / 6}, {0.5, 1. / 6}, {5. / 6, 1. / 6}, {1. / 6, 0.5},
        {5. / 6, 0.5}, {1. / 6, 5. / 6}, {0.5, 5. / 6}, {5. / 6, 5. / 6}, {0.5, 0.5}};
    for (const auto& s : starts) {
        Real u = leaf.u0 + s[0] * du, v = leaf.v0 + s[1] * dv;
        bool converged = false;
        for (int it = 0; it < 12; ++it) {
            Vector3 su, sv;
            Point3 p = eval(leaf.patch, u, v, &su, &sv);
            Vector3 pv(p.x, p.y, p.z);
            Real f1 = dot(n1, pv) + d1, f2 = dot(n2, pv) + d2;
            if (std::abs(f1) < tol && std::abs(f2) < tol) {
                converged = true;
                break;
            }
            Real a = dot(n1, su), b = dot(n1, sv), c = dot(n2, su), d = dot(n2, sv);
            Real det = a * d - b * c;
            if (det == 0) break;
            u -= (d * f1 - b * f2) / det;
            v -= (a * f2 - c * f1) / det;
            // Far outside this sub-patch: another one (or none) holds the root.
            if (u < leaf.u0 - du || u > leaf.u1 + du || v < leaf.v0 - dv ||
                v > leaf.v1 + dv)
                break;
        }
        if (!converged) continue;
        // The root belongs to this sub-patch if its domain holds it, give or take
        // rounding: a root on a shared border may then be found by both neighbours (at
        // the same t), but never by neither.
        Real eu = 1e-9 * du, ev = 1e-9 * dv;
        if (u < leaf.u0 - eu || u > leaf.u1 + eu || v < leaf.v0 - ev || v > leaf.v1 + ev)
            continue;
        u = std::clamp(u, Real(0), Real(1));
        v = std::clamp(v, Real(0), Real(1));
        Point3 p = eval(leaf.patch, u, v);
        Real t = dot(p - ray.origin, ray.direction) / dot(ray.direction, ray.direction);
        if (!(t > tmin && t < tmax)) return false;
        hit->t = t;
        hit->u = u;
        hit->v = v;
        return true;
    }
    return false;
}

void BezierPatches::fill(const Ray&, const ShapeHit& hit, IsectPoint* isect) const {
    const Leaf& leaf = leaves_[hit.prim];
    Vector3 su, sv;
    isect->point = eval(leaf.patch, hit.u, hit.v, &su, &sv);
    Vector3 n = cross(su, sv);
    if (length_squared(n) == 0) {
        // A degenerate corner (the lid's pole): the normal from a point just inside.
        Real u = std::clamp(hit.u, 1e-4, 1 - 1e-4), v = std::clamp(hit.v, 1e-4, 1 - 1e-4);
        eval(leaf.patch, u, v, &su, &sv);
        n = cross(su, sv);
    }
    isect->geometric_normal =
        length_squared(n) > 0 ? Normal3(normalize(n)) : Normal3(0, 1, 0);
    isect->normal = isect->geometric_normal;
    isect->t = hit.t;
    isect->uv = {hit.u, hit.v};
    isect->object_point = object_from_world_(isect->point);
    isect->shape = id;
    isect->object_key = id;
    isect->prim = hit.prim;
    isect->material = material;
    isect->error = kOffsetScale * (max_abs_component(isect->point) + extent_);
}

}  // namespace snell
