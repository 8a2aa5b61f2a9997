#include "snell/geometry/bezier_patch.h"

#include <algorithm>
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
                BezierNet sub;
                for (int j = 0; j < 4; ++j) {
                    auto col = restrict_curve(
                        {rows[0][j], rows[1][j], rows[2][j], rows[3][j]}, v0, v1);
                    for (int i = 0; i < 4; ++i) {
                        sub[4 * i + j] = col[i];
                        box.extend(col[i]);
                    }
                }
                // Pad flat boxes a little: Newton's roots may sit on a face.
                Real pad = 1e-9 * (box.max_abs() + length(box.diagonal()));
                box.lo = box.lo - Vector3(pad, pad, pad);
                box.hi = box.hi + Vector3(pad, pad, pad);
                leaves_.push_back({box, k, u0, u1, v0, v1, sub});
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

bool BezierPatches::newton(uint32_t k, Vector3 n1, Real d1, Vector3 n2, Real d2, Real tol,
                           Real u0, Real u1, Real v0, Real v1, Real* uo, Real* vo) const {
    Real du = u1 - u0, dv = v1 - v0;
    Real u = *uo, v = *vo;
    for (int it = 0; it < 16; ++it) {
        Vector3 su, sv;
        Point3 p = eval(k, u, v, &su, &sv);
        Vector3 pv(p.x, p.y, p.z);
        Real f1 = dot(n1, pv) + d1, f2 = dot(n2, pv) + d2;
        if (std::abs(f1) < tol && std::abs(f2) < tol) {
            // Inside the domain, give or take the parameters' error at convergence (a
            // distance `tol` from the planes can be 1e-10 in u or v where the patch
            // moves slowly): a root on a shared border may then be found by both
            // neighbours (at the same t), but never by neither.
            const Real e = 1e-7;
            if (u < u0 - e || u > u1 + e || v < v0 - e || v > v1 + e) return false;
            *uo = std::clamp(u, Real(0), Real(1));
            *vo = std::clamp(v, Real(0), Real(1));
            return true;
        }
        Real a = dot(n1, su), b = dot(n1, sv), c = dot(n2, su), d = dot(n2, sv);
        Real det = a * d - b * c;
        if (det == 0) return false;
        u -= (d * f1 - b * f2) / det;
        v -= (a * f2 - c * f1) / det;
        // Far outside this part: another one (or none) holds the root.
        if (!(u > u0 - du && u < u1 + du && v > v0 - dv && v < v1 + dv)) return false;
    }
    return false;
}

namespace {

// A control net in the ray's frame: x and y are the distances to two planes through the
// ray, z the ray parameter. Affine, so de Casteljau's halving works on it directly.
using RayNet = std::array<Vector3, 16>;

// Splits the cubic with control points c[0], c[s], c[2s], c[3s] at 1/2 into lo and hi.
void halve(const Vector3* c, int s, Vector3* lo, Vector3* hi) {
    Vector3 p0 = c[0], p1 = c[s], p2 = c[2 * s], p3 = c[3 * s];
    Vector3 a = (p0 + p1) * 0.5, b = (p1 + p2) * 0.5, d = (p2 + p3) * 0.5;
    Vector3 e = (a + b) * 0.5, f = (b + d) * 0.5, m = (e + f) * 0.5;
    lo[0] = p0, lo[s] = a, lo[2 * s] = e, lo[3 * s] = m;
    hi[0] = m, hi[s] = f, hi[2 * s] = d, hi[3 * s] = p3;
}

}  // namespace

bool BezierPatches::intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                              ShapeHit* hit) const {
    const Leaf& leaf = leaves_[prim];
    // Two planes whose intersection is the ray: n1 . p + d1 = 0 and n2 . p + d2 = 0.
    Vector3 n1, n2;
    coordinate_system(normalize(ray.direction), &n1, &n2);
    Vector3 o(ray.origin.x, ray.origin.y, ray.origin.z);
    Real d1 = -dot(n1, o), d2 = -dot(n2, o);
    Real inv_dd = 1 / dot(ray.direction, ray.direction);
    Real scale = extent_ + max_abs_component(o);
    Real tol = 1e-12 * scale;  // Newton's: how near both planes a root must be
    Real pad = 1e-9 * scale;   // the hull test's allowance for rounding
    RayNet net;
    for (int i = 0; i < 16; ++i) {
        Vector3 p(leaf.net[i].x, leaf.net[i].y, leaf.net[i].z);
        net[i] =
            Vector3(dot(n1, p) + d1, dot(n2, p) + d2, dot(p - o, ray.direction) * inv_dd);
    }
    Real best = tmax;
    bool found = false;
    // Depth-first over the quarters, nearest hull first; `best` prunes the rest.
    auto visit = [&](auto& self, const RayNet& c, Real u0, Real u1, Real v0, Real v1,
                     int depth) -> void {
        Real lo[3] = {kInfinity, kInfinity, kInfinity},
             hi[3] = {-kInfinity, -kInfinity, -kInfinity};
        for (const Vector3& p : c)
            for (int a = 0; a < 3; ++a)
                lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
        if (lo[0] > pad || hi[0] < -pad || lo[1] > pad || hi[1] < -pad) return;
        Real tpad = pad * std::sqrt(inv_dd);
        if (hi[2] < tmin - tpad || lo[2] > best + tpad) return;
        if (depth == 3) {
            Real u = (u0 + u1) / 2, v = (v0 + v1) / 2;
            if (!newton(leaf.patch, n1, d1, n2, d2, tol, u0, u1, v0, v1, &u, &v)) return;
            Point3 p = eval(leaf.patch, u, v);
            Real t = dot(p - ray.origin, ray.direction) * inv_dd;
            if (t > tmin && t < best) {
                best = t;
                hit->t = t;
                hit->u = u;
                hit->v = v;
                found = true;
            }
            return;
        }
        // Halve the rows (u), then the columns (v) of both halves.
        RayNet left, right, q[4];
        for (int i = 0; i < 4; ++i) halve(&c[4 * i], 1, &left[4 * i], &right[4 * i]);
        for (int j = 0; j < 4; ++j) {
            halve(&left[j], 4, &q[0][j], &q[2][j]);
            halve(&right[j], 4, &q[1][j], &q[3][j]);
        }
        Real um = (u0 + u1) / 2, vm = (v0 + v1) / 2;
        const Real box[4][4] = {
            {u0, um, v0, vm}, {um, u1, v0, vm}, {u0, um, vm, v1}, {um, u1, vm, v1}};
        Real near[4];
        int order[4] = {0, 1, 2, 3};
        for (int k = 0; k < 4; ++k) {
            near[k] = kInfinity;
            for (const Vector3& p : q[k]) near[k] = std::min(near[k], p.z);
        }
        std::sort(order, order + 4, [&](int a, int b) { return near[a] < near[b]; });
        for (int k : order)
            self(self, q[k], box[k][0], box[k][1], box[k][2], box[k][3], depth + 1);
    };
    visit(visit, net, leaf.u0, leaf.u1, leaf.v0, leaf.v1, 0);
    return found;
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
    isect->interior = interior;
    isect->error = kOffsetScale * (max_abs_component(isect->point) + extent_);
}

}  // namespace snell
