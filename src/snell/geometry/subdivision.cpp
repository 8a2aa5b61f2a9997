#include "snell/geometry/subdivision.h"

#include <cmath>
#include <unordered_map>

namespace snell {
namespace {

struct Edge {
    uint32_t a, b;              // the ends, a < b
    uint32_t opposite[2] = {};  // the corners across it (the first two faces)
    int faces = 0;
    uint32_t point = 0;  // its new vertex in the next level
};

uint64_t edge_key(uint32_t a, uint32_t b) {
    return a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a;
}

// One level's connectivity: the edges (in the order faces first name them), each
// vertex's neighbours, and the neighbours along boundary (or non-manifold) edges.
struct Topology {
    std::vector<Edge> edges;
    std::unordered_map<uint64_t, uint32_t> index;
    std::vector<std::vector<uint32_t>> ring, boundary;

    explicit Topology(const MeshData& m) {
        index.reserve(m.indices.size() * 2);
        for (const auto& f : m.indices)
            for (int k = 0; k < 3; ++k) {
                uint32_t a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
                auto [it, fresh] = index.emplace(edge_key(a, b), uint32_t(edges.size()));
                if (fresh) edges.push_back({std::min(a, b), std::max(a, b)});
                Edge& e = edges[it->second];
                if (e.faces < 2) e.opposite[e.faces] = c;
                ++e.faces;
            }
        ring.resize(m.positions.size());
        boundary.resize(m.positions.size());
        for (const Edge& e : edges) {
            ring[e.a].push_back(e.b);
            ring[e.b].push_back(e.a);
            if (e.faces != 2) {
                boundary[e.a].push_back(e.b);
                boundary[e.b].push_back(e.a);
            }
        }
    }
};

Point3 weighted(const Point3& p, double w, const Vector3& sum) {
    return Point3(Vector3(p.x, p.y, p.z) * w + sum);
}

Vector3 vec(const Point3& p) { return Vector3(p.x, p.y, p.z); }

Vector3 sum_of(const std::vector<Point3>& p, const std::vector<uint32_t>& ids) {
    Vector3 s(0, 0, 0);
    for (uint32_t i : ids) s += Vector3(p[i].x, p[i].y, p[i].z);
    return s;
}

double loop_beta(size_t n) { return n == 3 ? 3.0 / 16 : 3.0 / (8.0 * double(n)); }

// The normals of the limit surface from the tangents of each vertex's ordered one-ring,
// as pbrt-v4 computes them: inside, S and T are the ring weighted by cos and sin of
// 2 pi j / n; on a boundary, S runs between the two boundary neighbours and T is the
// curve-normal mask of the ring's valence. Where a ring cannot be ordered (a
// non-manifold vertex) the area-weighted normal stands; each normal is turned to the
// side the triangles' winding faces.
std::vector<Normal3> limit_normals(const MeshData& m, const Topology& t) {
    std::vector<Normal3> area = compute_vertex_normals(m);
    std::vector<std::vector<std::pair<uint32_t, uint32_t>>> fan(m.positions.size());
    for (const auto& f : m.indices)
        for (int k = 0; k < 3; ++k) fan[f[k]].push_back({f[(k + 1) % 3], f[(k + 2) % 3]});
    std::vector<Normal3> out = area;
    std::vector<uint32_t> ring;
    for (size_t v = 0; v < fan.size(); ++v) {
        const auto& f = fan[v];
        if (f.empty()) continue;
        bool boundary = !t.boundary[v].empty();
        auto successor = [&](uint32_t a, uint32_t* b) {
            for (const auto& [from, to] : f)
                if (from == a) return *b = to, true;
            return false;
        };
        uint32_t start = f[0].first;
        if (boundary) {  // the neighbour no face leads to
            bool found = false;
            for (const auto& [from, to] : f) {
                bool reached = false;
                for (const auto& e : f) reached = reached || e.second == from;
                if (!reached) start = from, found = true;
            }
            if (!found) continue;
        }
        ring.assign(1, start);
        uint32_t cur = start, nxt;
        while (ring.size() <= f.size() + 1 && successor(cur, &nxt) && nxt != start)
            ring.push_back(cur = nxt);
        if (ring.size() != f.size() + (boundary ? 1 : 0)) continue;
        const std::vector<Point3>& p = m.positions;
        const size_t n = ring.size();
        Vector3 S(0, 0, 0), T(0, 0, 0);
        if (!boundary) {
            for (size_t j = 0; j < n; ++j) {
                S += vec(p[ring[j]]) * std::cos(2 * kPi * double(j) / double(n));
                T += vec(p[ring[j]]) * std::sin(2 * kPi * double(j) / double(n));
            }
        } else {
            S = vec(p[ring[n - 1]]) - vec(p[ring[0]]);
            Vector3 c = vec(p[v]);
            if (n == 2) {
                T = vec(p[ring[0]]) + vec(p[ring[1]]) - c * 2;
            } else if (n == 3) {
                T = vec(p[ring[1]]) - c;
            } else if (n == 4) {
                T = vec(p[ring[0]]) * -1 + vec(p[ring[1]]) * 2 + vec(p[ring[2]]) * 2 -
                    vec(p[ring[3]]) - c * 2;
            } else {
                double theta = kPi / double(n - 1);
                T = (vec(p[ring[0]]) + vec(p[ring[n - 1]])) * std::sin(theta);
                for (size_t k = 1; k + 1 < n; ++k)
                    T += vec(p[ring[k]]) *
                         ((2 * std::cos(theta) - 2) * std::sin(double(k) * theta));
                T = -T;
            }
        }
        Vector3 nn = cross(S, T);
        if (!(length(nn) > 0)) continue;
        nn = normalize(nn);
        if (dot(nn, Vector3(area[v])) < 0) nn = -nn;
        out[v] = Normal3(nn);
    }
    return out;
}

}  // namespace

MeshData loop_subdivide(const MeshData& control, int levels) {
    MeshData m;
    m.positions = control.positions;
    m.indices = control.indices;
    m.face_material = control.face_material;
    m.materials = control.materials;
    m.corner_uvs = control.corner_uvs;
    for (int level = 0; level < levels; ++level) {
        Topology t(m);
        const std::vector<Point3>& p = m.positions;
        MeshData next;
        next.materials = m.materials;
        next.corner_uvs = m.corner_uvs;
        next.positions.resize(p.size());
        // Old vertices, moved: interior by Loop's mask, boundary by the curve's, and a
        // corner (a boundary vertex with other than two boundary edges) kept.
        for (size_t v = 0; v < p.size(); ++v) {
            const auto &ring = t.ring[v], &bnd = t.boundary[v];
            if (ring.empty()) {
                next.positions[v] = p[v];
            } else if (bnd.empty()) {
                double beta = loop_beta(ring.size());
                next.positions[v] = weighted(p[v], 1 - double(ring.size()) * beta,
                                             sum_of(p, ring) * beta);
            } else if (bnd.size() == 2) {
                next.positions[v] = weighted(p[v], 0.75, sum_of(p, bnd) * 0.125);
            } else {
                next.positions[v] = p[v];
            }
        }
        // New edge points.
        for (Edge& e : t.edges) {
            e.point = uint32_t(next.positions.size());
            Vector3 ends = vec(p[e.a]) + vec(p[e.b]);
            if (e.faces == 2)
                next.positions.push_back(
                    Point3(ends * 0.375 +
                           (vec(p[e.opposite[0]]) + vec(p[e.opposite[1]])) * 0.125));
            else
                next.positions.push_back(Point3(ends * 0.5));
        }
        // Each triangle as four, in its winding.
        next.indices.reserve(m.indices.size() * 4);
        for (size_t f = 0; f < m.indices.size(); ++f) {
            const auto& tri = m.indices[f];
            uint32_t e[3];
            for (int k = 0; k < 3; ++k)
                e[k] = t.edges[t.index.at(edge_key(tri[k], tri[(k + 1) % 3]))].point;
            next.indices.push_back({tri[0], e[0], e[2]});
            next.indices.push_back({tri[1], e[1], e[0]});
            next.indices.push_back({tri[2], e[2], e[1]});
            next.indices.push_back({e[0], e[1], e[2]});
            if (!m.face_material.empty())
                for (int k = 0; k < 4; ++k)
                    next.face_material.push_back(m.face_material[f]);
        }
        m = std::move(next);
    }
    // The limit positions: interior gamma = 1 / (n + 3 / (8 beta)); on a boundary the
    // cubic B-spline's 2/3 and 1/6, 1/6 (pbrt-v4 weighs 3/5 and 1/5, 1/5, which moves a
    // boundary vertex by a thirtieth of its curve's second difference).
    Topology t(m);
    std::vector<Point3> limit(m.positions.size());
    for (size_t v = 0; v < limit.size(); ++v) {
        const auto &ring = t.ring[v], &bnd = t.boundary[v];
        const std::vector<Point3>& p = m.positions;
        if (ring.empty()) {
            limit[v] = p[v];
        } else if (bnd.empty()) {
            double n = double(ring.size()),
                   g = 1 / (n + 3 / (8 * loop_beta(ring.size())));
            limit[v] = weighted(p[v], 1 - n * g, sum_of(p, ring) * g);
        } else if (bnd.size() == 2) {
            limit[v] = weighted(p[v], 2.0 / 3, sum_of(p, bnd) * (1.0 / 6));
        } else {
            limit[v] = p[v];
        }
    }
    m.positions = std::move(limit);
    m.normals = limit_normals(m, t);
    return m;
}

}  // namespace snell
