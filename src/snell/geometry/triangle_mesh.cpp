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
    // Watertight: every undirected edge used by exactly two triangles.
    std::vector<uint64_t> edges;
    edges.reserve(indices_.size() * 3);
    for (const auto& f : indices_)
        for (int k = 0; k < 3; ++k) {
            uint64_t a = f[k], c = f[(k + 1) % 3];
            edges.push_back(std::min(a, c) << 32 | std::max(a, c));
        }
    std::sort(edges.begin(), edges.end());
    closed_ = !edges.empty();
    for (size_t i = 0; i < edges.size() && closed_;) {
        size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        closed_ = j - i == 2;
        i = j;
    }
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
    hit->t = t;
    hit->u = b1;
    hit->v = b2;
    return true;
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
    isect->geometric_normal = Normal3(normalize(ng));
    if (!normals_.empty()) {
        Normal3 n = normals_[f[0]] * b0 + normals_[f[1]] * b1 + normals_[f[2]] * b2;
        isect->normal = length_squared(n) > 0 ? normalize(n) : isect->geometric_normal;
    } else {
        isect->normal = isect->geometric_normal;
    }
    Vector3 e1 = p1 - p0, e2 = p2 - p0;
    if (!uvs_.empty()) {
        const Point2 &u0 = uvs_[f[0]], &u1 = uvs_[f[1]], &u2 = uvs_[f[2]];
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
    isect->barycentric[0] = b0;
    isect->barycentric[1] = b1;
    isect->barycentric[2] = b2;
    isect->object_point = object_from_world_(isect->point);
    isect->shape = id;
    isect->object_key = id;
    isect->prim = prim;
    isect->material = material_of(prim);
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

}  // namespace snell
