#include "snell/geometry/triangle_mesh.h"

#include <algorithm>

#include "snell/geometry/triangle.h"
#include "snell/sampling/warp.h"

namespace snell {

std::vector<Normal3> compute_vertex_normals(const MeshData& mesh) {
    std::vector<Vector3> acc(mesh.positions.size());
    for (const auto& f : mesh.indices) {
        // The cross product's length is twice the area: area weighting for free.
        Vector3 n = cross(mesh.positions[f[1]] - mesh.positions[f[0]],
                          mesh.positions[f[2]] - mesh.positions[f[0]]);
        for (uint32_t i : f) acc[i] += n;
    }
    std::vector<Normal3> out(acc.size());
    for (size_t i = 0; i < acc.size(); ++i)
        out[i] =
            length_squared(acc[i]) > 0 ? Normal3(normalize(acc[i])) : Normal3(0, 1, 0);
    return out;
}

TriangleMesh::TriangleMesh(const Transform& world_from_object, MeshData data)
    : object_from_world_(world_from_object.inverse()),
      uvs_(std::move(data.uvs)),
      corner_uvs_(data.corner_uvs),
      indices_(std::move(data.indices)),
      face_material_(std::move(data.face_material)),
      materials_(std::move(data.materials)) {
    positions_.reserve(data.positions.size());
    Bounds3 b;
    for (const Point3& p : data.positions) {
        Point3 w = world_from_object(p);
        positions_.emplace_back(float(w.x), float(w.y), float(w.z));
        b.extend(positions_.back());
    }
    normals_.reserve(data.normals.size());
    for (const Normal3& n : data.normals) {
        Normal3 w = world_from_object(n);
        normals_.push_back(length_squared(w) > 0 ? normalize(w) : w);
    }
    extent_ = b.empty() ? 0 : length(b.diagonal());
    // Tangents are one per position or none (a zero tangent: the uvs' own dp/du).
    if (data.tangents.size() != data.positions.size()) data.tangents.clear();
    tangents_.reserve(data.tangents.size());
    for (const auto& t : data.tangents) {
        Vector3 w = world_from_object(Vector3(t[0], t[1], t[2]));
        tangents_.push_back(
            {float(w.x), float(w.y), float(w.z), float(t[3] < 0 ? -1 : 1)});
    }
    // A mirroring transform (negative determinant) would turn the faces' winding, and
    // with it their normals, inside out: keep the side the file calls outward.
    const auto& m = world_from_object.matrix().m;
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    // The faces' order of corners stays (per-corner data and barycentrics refer to it);
    // the geometric normal is negated instead.
    flip_ = det < 0;
    // Mirrored, cross(n, t) turns to the other side of the bitangent it meant.
    if (flip_)
        for (auto& t : tangents_) t[3] = -t[3];
    closed_ = is_closed(indices_, positions_.size());
}

// Watertight: every undirected edge used by exactly two triangles. The edges are
// bucketed by their lower vertex (a counting sort: linear, where sorting the 3F edges
// took a twentieth of a large mesh's load), and each vertex's few upper vertices must
// come in pairs.
bool TriangleMesh::is_closed(const std::vector<std::array<uint32_t, 3>>& faces,
                             size_t vertices) {
    if (faces.empty()) return false;
    std::vector<uint32_t> start(vertices + 1, 0);
    for (const auto& f : faces)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = f[k], c = f[(k + 1) % 3];
            if (std::min(a, c) >= vertices) return false;
            ++start[std::min(a, c) + 1];
        }
    for (size_t v = 0; v < vertices; ++v) start[v + 1] += start[v];
    std::vector<uint32_t> upper(start[vertices]), fill(start.begin(), start.end() - 1);
    for (const auto& f : faces)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = f[k], c = f[(k + 1) % 3];
            upper[fill[std::min(a, c)]++] = std::max(a, c);
        }
    for (size_t v = 0; v < vertices; ++v) {
        uint32_t* b = upper.data() + start[v];
        uint32_t* e = upper.data() + start[v + 1];
        if ((e - b) % 2 != 0) return false;
        std::sort(b, e);  // a vertex has a handful of edges
        for (uint32_t* p = b; p != e; p += 2)
            if (p[0] != p[1] || (p + 2 != e && p[2] == p[0])) return false;
    }
    return true;
}

Bounds3 TriangleMesh::bounds(uint32_t prim) const {
    const auto& f = indices_[prim];
    Bounds3 b(positions_[f[0]]);
    b.extend(positions_[f[1]]);
    b.extend(positions_[f[2]]);
    return b;
}

bool TriangleMesh::intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                             ShapeHit* hit) const {
    const auto& f = indices_[prim];
    Real t, b1, b2;
    if (!intersect_triangle(TriangleRay(ray), positions_[f[0]], positions_[f[1]],
                            positions_[f[2]], tmin, tmax, &t, &b1, &b2))
        return false;
    if (masked_) {
        if (const SurfaceMask* m = mask_of(prim)) {
            IsectPoint at;
            at.t = t;
            at.shape = id;
            fill_at(prim, b1, b2, &at);
            if (m->cut_away(at, ray)) return false;
        }
    }
    hit->t = t;
    hit->u = b1;
    hit->v = b2;
    return true;
}

void TriangleMesh::set_masks(std::vector<const SurfaceMask*> per_slot,
                             const SurfaceMask* own) {
    masks_ = std::move(per_slot);
    own_mask_ = own;
    masked_ = own != nullptr;
    for (const SurfaceMask* m : masks_) masked_ = masked_ || m != nullptr;
}

void TriangleMesh::fill(const Ray&, const ShapeHit& hit, IsectPoint* isect) const {
    isect->t = hit.t;
    fill_at(hit.prim, hit.u, hit.v, isect);
}

void TriangleMesh::fill_at(uint32_t prim, Real b1, Real b2, IsectPoint* isect) const {
    const auto& f = indices_[prim];
    Real b0 = 1 - b1 - b2;
    const Point3 &p0 = positions_[f[0]], &p1 = positions_[f[1]], &p2 = positions_[f[2]];
    // The point from the barycentrics: its error is relative to the vertices, not to
    // the distance the ray travelled.
    isect->point =
        Point3(Vector3(p0.x, p0.y, p0.z) * b0 + Vector3(p1.x, p1.y, p1.z) * b1 +
               Vector3(p2.x, p2.y, p2.z) * b2);
    Vector3 ng = cross(p1 - p0, p2 - p0);
    isect->geometric_normal = Normal3(normalize(flip_ ? -ng : ng));
    if (!normals_.empty()) {
        const Normal3 &n0 = normals_[f[0]], &n1 = normals_[f[1]], &n2 = normals_[f[2]];
        Normal3 n = n0 * b0 + n1 * b1 + n2 * b2;
        isect->normal = length_squared(n) > 0 ? normalize(n) : isect->geometric_normal;
        // Hanika's offset: the point lifted above each vertex's tangent plane it lies
        // below, the lifts blended by the barycentrics (a point above every plane, on a
        // locally concave surface, stays where it is).
        Vector3 lift;
        const Point3* p[3] = {&p0, &p1, &p2};
        const Normal3* nv[3] = {&n0, &n1, &n2};
        const Real b[3] = {b0, b1, b2};
        for (int k = 0; k < 3; ++k) {
            Real len2 = length_squared(*nv[k]);
            if (!(len2 > 0)) continue;
            Vector3 nk = Vector3(*nv[k]) / std::sqrt(len2);
            Real below = std::min(Real(0), dot(isect->point - *p[k], nk));
            lift -= nk * (b[k] * below);
        }
        isect->terminator_offset = lift;
    } else {
        isect->normal = isect->geometric_normal;
    }
    Vector3 e1 = p1 - p0, e2 = p2 - p0;
    if (!uvs_.empty() || corner_uvs_) {
        // The vertices' uvs, or the same corner uvs on every triangle.
        const Point2 &u0 = uvs_.empty() ? (*corner_uvs_)[0] : uvs_[f[0]],
                     &u1 = uvs_.empty() ? (*corner_uvs_)[1] : uvs_[f[1]],
                     &u2 = uvs_.empty() ? (*corner_uvs_)[2] : uvs_[f[2]];
        isect->uv = {u0.x * b0 + u1.x * b1 + u2.x * b2,
                     u0.y * b0 + u1.y * b1 + u2.y * b2};
        // dp/du and dp/dv from the uv differences (pbrt's triangle): solve
        // [du1 dv1; du2 dv2] [dpdu; dpdv] = [e1; e2].
        Real du1 = u1.x - u0.x, dv1 = u1.y - u0.y, du2 = u2.x - u0.x, dv2 = u2.y - u0.y;
        Real det = du1 * dv2 - dv1 * du2;
        if (std::abs(det) > 1e-14) {
            isect->dpdu = (e1 * dv2 - e2 * dv1) / det;
            isect->dpdv = (e2 * du1 - e1 * du2) / det;
        } else {
            isect->dpdu = e1;
            isect->dpdv = e2;
        }
    } else {
        isect->uv = {b1, b2};
        isect->dpdu = e1;
        isect->dpdv = e2;
    }
    if (!tangents_.empty()) {
        // The vertices' tangents, blended and made perpendicular to the shading normal,
        // replace dp/du's direction; dp/dv takes the bitangent's side. Their lengths
        // stay the uvs' (a bump's slope is per unit u and v).
        const auto &t0 = tangents_[f[0]], &t1 = tangents_[f[1]], &t2 = tangents_[f[2]];
        Vector3 t(t0[0] * b0 + t1[0] * b1 + t2[0] * b2,
                  t0[1] * b0 + t1[1] * b1 + t2[1] * b2,
                  t0[2] * b0 + t1[2] * b1 + t2[2] * b2);
        Vector3 n(isect->normal);
        t = t - n * dot(n, t);
        if (length_squared(t) > 1e-20) {
            t = normalize(t);
            double w = t0[3] * b0 + t1[3] * b1 + t2[3] * b2 < 0 ? -1 : 1;
            isect->dpdu = t * length(isect->dpdu);
            isect->dpdv = cross(n, t) * (w * length(isect->dpdv));
        }
    }
    isect->barycentric[0] = b0;
    isect->barycentric[1] = b1;
    isect->barycentric[2] = b2;
    isect->object_point = object_from_world_(isect->point);
    isect->shape = id;
    isect->object_key = id;
    isect->prim = prim;
    isect->material = material_of(prim);
    isect->interior = interior;
    isect->error = kOffsetScale * (max_abs_component(isect->point) + extent_);
}

Real TriangleMesh::area(uint32_t prim) const {
    const auto& f = indices_[prim];
    return 0.5 * length(cross(positions_[f[1]] - positions_[f[0]],
                              positions_[f[2]] - positions_[f[0]]));
}

std::optional<ShapeSample> TriangleMesh::sample_area(uint32_t prim, Point2 u) const {
    Real a = area(prim);
    if (!(a > 0)) return std::nullopt;
    Real b[3];
    sample_uniform_triangle(u, b);
    ShapeSample s;
    fill_at(prim, b[1], b[2], &s.isect);
    s.pdf = 1 / a;
    return s;
}

namespace {

// Solid angles in this range are sampled on the sphere; outside it, by area (pbrt-v4's
// bounds: below, the spherical triangle is numerically delicate and area sampling is as
// good; above, it nearly covers the hemisphere).
constexpr Real kMinSphericalSolidAngle = 3e-4, kMaxSphericalSolidAngle = 6.22;

// The solid angle of the triangle abc seen from p (Van Oosterom and Strackee 1983).
Real spherical_triangle_area(const Vector3& a, const Vector3& b, const Vector3& c) {
    return std::abs(
        2 * std::atan2(dot(a, cross(b, c)), 1 + dot(a, b) + dot(a, c) + dot(b, c)));
}

Vector3 gram_schmidt(const Vector3& v, const Vector3& w) { return v - w * dot(v, w); }

}  // namespace

std::optional<ShapeSample> TriangleMesh::sample_toward(uint32_t prim, const Point3& ref,
                                                       Point2 u) const {
    const auto& f = indices_[prim];
    const Point3 &p0 = positions_[f[0]], &p1 = positions_[f[1]], &p2 = positions_[f[2]];
    Vector3 a = p0 - ref, b = p1 - ref, c = p2 - ref;
    if (!(length_squared(a) > 0 && length_squared(b) > 0 && length_squared(c) > 0))
        return Shape::sample_toward(prim, ref, u);
    a = normalize(a), b = normalize(b), c = normalize(c);
    Real sa = spherical_triangle_area(a, b, c);
    if (!(sa >= kMinSphericalSolidAngle && sa <= kMaxSphericalSolidAngle))
        return Shape::sample_toward(prim, ref, u);
    // Arvo's method: choose the sub-triangle of area u0 * A by the vertex c' on the arc
    // from a to c, then the point on the arc from b to c' by u1. The angle alpha at a
    // enters only through its cosine and sine (from the planes' normals) and the area A
    // is the one above, so one sine-cosine pair is the whole trigonometry.
    Vector3 nab = cross(a, b), nca = cross(c, a);
    if (length_squared(nab) == 0 || length_squared(nca) == 0 ||
        length_squared(cross(b, c)) == 0)
        return Shape::sample_toward(prim, ref, u);
    nab = normalize(nab), nca = normalize(nca);
    Real cos_alpha = std::clamp(-dot(nab, nca), Real(-1), Real(1));
    Real sin_alpha = safe_sqrt(1 - cos_alpha * cos_alpha);
    Real A = sa;
    // phi = A' - alpha with A' = pi + u0 A: sin(phi) = -sin(u0 A - alpha), likewise cos.
    Real s_ua = std::sin(u.x * A), c_ua = std::cos(u.x * A);
    Real sin_phi = -(s_ua * cos_alpha - c_ua * sin_alpha);
    Real cos_phi = -(c_ua * cos_alpha + s_ua * sin_alpha);
    Real k1 = cos_phi + cos_alpha, k2 = sin_phi - sin_alpha * dot(a, b);
    Real denom = (k2 * sin_phi + k1 * cos_phi) * sin_alpha;
    Real cos_bp =
        denom != 0 ? (k2 + (k2 * cos_phi - k1 * sin_phi) * cos_alpha) / denom : 1;
    cos_bp = std::clamp(cos_bp, Real(-1), Real(1));
    Real sin_bp = safe_sqrt(1 - cos_bp * cos_bp);
    Vector3 ca = gram_schmidt(c, a);
    if (!(length_squared(ca) > 0)) return Shape::sample_toward(prim, ref, u);
    Vector3 cp = a * cos_bp + normalize(ca) * sin_bp;
    Real cos_t = 1 - u.y * (1 - dot(cp, b));
    Real sin_t = safe_sqrt(1 - cos_t * cos_t);
    Vector3 cpb = gram_schmidt(cp, b);
    if (!(length_squared(cpb) > 0)) return Shape::sample_toward(prim, ref, u);
    Vector3 w = normalize(b * cos_t + normalize(cpb) * sin_t);
    // Where the direction meets the triangle: its barycentrics (Moller-Trumbore).
    Vector3 e1 = p1 - p0, e2 = p2 - p0;
    Vector3 s1 = cross(w, e2);
    Real det = dot(s1, e1);
    if (det == 0) return Shape::sample_toward(prim, ref, u);
    Vector3 d = ref - p0;
    Real b1 = dot(d, s1) / det;
    Real b2 = dot(w, cross(d, e1)) / det;
    b1 = std::clamp(b1, Real(0), Real(1));
    b2 = std::clamp(b2, Real(0), Real(1));
    if (b1 + b2 > 1) {
        Real t = b1 + b2;
        b1 /= t, b2 /= t;
    }
    ShapeSample s;
    fill_at(prim, b1, b2, &s.isect);
    s.pdf = 1 / A;
    return s;
}

Real TriangleMesh::pdf_toward(uint32_t prim, const Point3& ref, const Vector3& wi,
                              const IsectPoint& on_shape) const {
    const auto& f = indices_[prim];
    Vector3 a = positions_[f[0]] - ref, b = positions_[f[1]] - ref,
            c = positions_[f[2]] - ref;
    if (!(length_squared(a) > 0 && length_squared(b) > 0 && length_squared(c) > 0))
        return Shape::pdf_toward(prim, ref, wi, on_shape);
    Real sa = spherical_triangle_area(normalize(a), normalize(b), normalize(c));
    if (!(sa >= kMinSphericalSolidAngle && sa <= kMaxSphericalSolidAngle))
        return Shape::pdf_toward(prim, ref, wi, on_shape);
    // The same degenerate cases sample() falls back from fall back here.
    Vector3 na = normalize(a), nb = normalize(b), nc = normalize(c);
    if (length_squared(cross(na, nb)) == 0 || length_squared(cross(nb, nc)) == 0 ||
        length_squared(cross(nc, na)) == 0)
        return Shape::pdf_toward(prim, ref, wi, on_shape);
    return 1 / sa;
}

}  // namespace snell
