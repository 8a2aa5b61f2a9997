#include "snell/accel/grid.h"

#include <algorithm>
#include <cmath>

#include "snell/accel/batch.h"
#include "snell/accel/cpu.h"
#include "snell/accel/mailbox.h"
#include "snell/accel/overlap.h"

namespace snell {

constexpr int kMaxResolution = 512;

Grid::Grid(const std::vector<const Shape*>& shapes, double lambda)
    : shapes_(shapes), avx2_(cpu_has_avx2()), mailbox_owner_(Mailbox::new_owner()) {
    PrimitiveSet set(shapes);
    prims_ = std::move(set.bounded);
    unbounded_ = std::move(set.unbounded);
    if (prims_.empty()) return;
    for (const Bounds3& b : set.bounds) bounds_.extend(b);
    // Pad flat boxes so every cell has a volume.
    Vector3 d = bounds_.diagonal();
    double pad = 1e-9 * (bounds_.max_abs() + length(d));
    for (int a = 0; a < 3; ++a)
        if (d[a] <= pad) bounds_.lo[a] -= pad, bounds_.hi[a] += pad;
    d = bounds_.diagonal();
    // Cells per axis: lambda N^(1/3) for a cube, scaled to the box's shape, i.e.
    // d_a * lambda * cbrt(N / V), about lambda^3 N cells in all.
    double n = static_cast<double>(prims_.size());
    double k = lambda * std::cbrt(n / (d.x * d.y * d.z));
    for (int a = 0; a < 3; ++a) {
        res_[a] = std::clamp(static_cast<int>(std::lround(d[a] * k)), 1, kMaxResolution);
        cell_size_[a] = d[a] / res_[a];
        inv_cell_size_[a] = res_[a] / d[a];
    }
    size_t cells = size_t(res_[0]) * res_[1] * res_[2];
    // Two passes (count, then fill) into one compressed list.
    auto range = [&](const Bounds3& b, int lo[3], int hi[3]) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = cell_of(b.lo[a], a);
            hi[a] = cell_of(b.hi[a], a);
        }
    };
    auto cell_box = [&](int x, int y, int z) {
        const int c[3] = {x, y, z};
        Bounds3 b;
        for (int a = 0; a < 3; ++a) {
            b.lo[a] = bounds_.lo[a] + c[a] * cell_size_[a];
            b.hi[a] = c[a] + 1 == res_[a] ? bounds_.hi[a]
                                          : bounds_.lo[a] + (c[a] + 1) * cell_size_[a];
        }
        return b;
    };
    // Cells are listed with a margin (see widened_cell): the range of candidate cells is
    // found from the primitive's bounds widened by at least the same margin.
    Real margin =
        2e-7 * (bounds_.max_abs() + std::max({cell_size_.x, cell_size_.y, cell_size_.z}));
    // Calls f(cell index) for every cell primitive i overlaps.
    auto for_cells = [&](uint32_t i, auto&& f) {
        const Bounds3& b = set.bounds[i];
        int lo[3], hi[3];
        range(Bounds3(b.lo - Vector3(margin, margin, margin),
                      b.hi + Vector3(margin, margin, margin)),
              lo, hi);
        bool one = lo[0] == hi[0] && lo[1] == hi[1] && lo[2] == hi[2];
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x)
                    if (one || primitive_overlaps(prims_[i], b, cell_box(x, y, z)))
                        f((size_t(z) * res_[1] + y) * res_[0] + x);
    };
    cell_start_.assign(cells + 1, 0);
    for (uint32_t i = 0; i < set.bounds.size(); ++i)
        for_cells(i, [&](size_t c) { ++cell_start_[c + 1]; });
    for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_prims_.resize(cell_start_[cells]);
    std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (uint32_t i = 0; i < set.bounds.size(); ++i)
        for_cells(i, [&](size_t c) { cell_prims_[fill[c]++] = i; });
    reorder_by_first_use(&cell_prims_, &prims_);
    for (int a = 0; a < 3; ++a) macro_res_[a] = (res_[a] + kMacro - 1) / kMacro;
    // Empty-space distances of the blocks (proximity clouds, Cohen and Sheffer 1994):
    // the Chebyshev distance, in blocks, to the nearest block holding a primitive, found
    // by a breadth-first search over the 26 neighbours from every occupied block.
    size_t blocks = size_t(macro_res_[0]) * macro_res_[1] * macro_res_[2];
    macro_dist_.assign(blocks, kFarBlock);
    std::vector<uint32_t> queue;
    auto block_index = [&](int x, int y, int z) {
        return (size_t(z) * macro_res_[1] + y) * macro_res_[0] + x;
    };
    for (int z = 0; z < res_[2]; ++z)
        for (int y = 0; y < res_[1]; ++y)
            for (int x = 0; x < res_[0]; ++x) {
                size_t c = (size_t(z) * res_[1] + y) * res_[0] + x;
                size_t b = block_index(x / kMacro, y / kMacro, z / kMacro);
                if (cell_start_[c + 1] > cell_start_[c] && macro_dist_[b] != 0) {
                    macro_dist_[b] = 0;
                    queue.push_back(static_cast<uint32_t>(b));
                }
            }
    for (size_t head = 0; head < queue.size(); ++head) {
        uint32_t b = queue[head];
        int x = static_cast<int>(b % macro_res_[0]);
        int y = static_cast<int>(b / macro_res_[0] % macro_res_[1]);
        int z = static_cast<int>(b / macro_res_[0] / macro_res_[1]);
        uint8_t d = macro_dist_[b];
        if (d + 1 >= kFarBlock) continue;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    int nx = x + dx, ny = y + dy, nz = z + dz;
                    if (nx < 0 || ny < 0 || nz < 0 || nx >= macro_res_[0] ||
                        ny >= macro_res_[1] || nz >= macro_res_[2])
                        continue;
                    size_t n = block_index(nx, ny, nz);
                    if (macro_dist_[n] != kFarBlock) continue;
                    macro_dist_[n] = static_cast<uint8_t>(d + 1);
                    queue.push_back(static_cast<uint32_t>(n));
                }
    }
}

int Grid::cell_of(Real x, int axis) const {
    int c = static_cast<int>((x - bounds_.lo[axis]) * inv_cell_size_[axis]);
    return std::clamp(c, 0, res_[axis] - 1);
}

size_t Grid::memory_bytes() const {
    return (prims_.size() + unbounded_.size()) * sizeof(FlatPrim) +
           (cell_start_.size() + cell_prims_.size()) * sizeof(uint32_t) +
           macro_dist_.size();
}

template <bool kAnyHit, class Isa>
inline bool Grid::traverse(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    RayContext rc(ray);
    bool found = test_primitives<kAnyHit>(shapes_, unbounded_.data(), unbounded_.size(),
                                          rc, tmin, &tmax, hit);
    if ((kAnyHit && found) || prims_.empty()) return found;
    Real t_enter;
    if (!intersect_bounds(bounds_, ray.origin, rc.inv_dir, rc.dir_is_neg, tmin, tmax,
                          &t_enter))
        return found;
    Mailbox::Scope mail(mailbox_owner_, prims_.size());
    // 3D-DDA set-up: the cell containing the entry point, the t of the next cell boundary
    // on each axis, and the t step between boundaries.
    Point3 p = ray.at(t_enter);
    int cell[3], step[3], stop[3];
    Real t_next[3], t_delta[3];
    for (int a = 0; a < 3; ++a) {
        cell[a] = cell_of(p[a], a);
        Real d = ray.direction[a];
        if (d > 0) {
            t_next[a] =
                t_enter + (bounds_.lo[a] + (cell[a] + 1) * cell_size_[a] - p[a]) / d;
            t_delta[a] = cell_size_[a] / d;
            step[a] = 1;
            stop[a] = res_[a];
        } else if (d < 0) {
            t_next[a] = t_enter + (bounds_.lo[a] + cell[a] * cell_size_[a] - p[a]) / d;
            t_delta[a] = -cell_size_[a] / d;
            step[a] = -1;
            stop[a] = -1;
        } else {
            t_next[a] = kInfinity;
            t_delta[a] = 0;
            step[a] = 0;
            stop[a] = -2;
        }
    }
    for (;;) {
        int m[3] = {cell[0] / kMacro, cell[1] / kMacro, cell[2] / kMacro};
        int dist =
            macro_dist_[(size_t(m[2]) * macro_res_[1] + m[1]) * macro_res_[0] + m[0]];
        if (dist > 0) {
            // An empty block at distance `dist` from the nearest occupied one: the cube
            // of (2 dist - 1)^3 blocks around it is empty. Leave the cube across its
            // nearest exit face, then restart the walk in the cell there (t from the
            // origin, so nothing accumulates).
            int exit_axis = -1, exit_face = 0;
            Real t_exit = kInfinity;
            for (int a = 0; a < 3; ++a) {
                if (step[a] == 0) continue;
                int face = step[a] > 0 ? std::min((m[a] + dist) * kMacro, res_[a])
                                       : std::max((m[a] - dist + 1) * kMacro, 0);
                Real t = (bounds_.lo[a] + face * cell_size_[a] - ray.origin[a]) /
                         ray.direction[a];
                if (t < t_exit) t_exit = t, exit_axis = a, exit_face = face;
            }
            if (exit_axis < 0 || tmax < t_exit) break;
            int next = step[exit_axis] > 0 ? exit_face : exit_face - 1;
            if (next == stop[exit_axis]) break;
            Point3 q = ray.at(t_exit);
            for (int a = 0; a < 3; ++a) {
                if (a == exit_axis) {
                    cell[a] = next;
                } else if (step[a] != 0) {
                    // Never behind where the walk already is along this axis.
                    int c = cell_of(q[a], a);
                    cell[a] = step[a] > 0 ? std::max(c, cell[a]) : std::min(c, cell[a]);
                }
                if (step[a] != 0) {
                    int face = step[a] > 0 ? cell[a] + 1 : cell[a];
                    t_next[a] = (bounds_.lo[a] + face * cell_size_[a] - ray.origin[a]) /
                                ray.direction[a];
                }
            }
            continue;
        }
        size_t c = (size_t(cell[2]) * res_[1] + cell[1]) * res_[0] + cell[0];
        Candidates<kAnyHit, Isa> cand(shapes_, rc, tmin, &tmax, hit, &found);
        for (uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            uint32_t i = cell_prims_[k];
            if (mail->first_visit(i) && cand.add(&prims_[i])) return true;
        }
        if (cand.finish()) return true;
        // Next cell: across the nearest boundary. A hit before it is the nearest.
        int axis = t_next[0] < t_next[1] ? (t_next[0] < t_next[2] ? 0 : 2)
                                         : (t_next[1] < t_next[2] ? 1 : 2);
        if (tmax < t_next[axis]) break;
        cell[axis] += step[axis];
        if (cell[axis] == stop[axis]) break;
        t_next[axis] += t_delta[axis];
    }
    return found;
}

#if SNELL_X86_DISPATCH
template <bool kAnyHit>
[[gnu::target("avx2"), gnu::flatten]] bool Grid::traverse_avx2(const Ray& ray, Real tmin,
                                                               Real tmax,
                                                               ShapeHit* hit) const {
    return traverse<kAnyHit, Avx2Triangles>(ray, tmin, tmax, hit);
}
#endif

bool Grid::intersect(const Ray& ray, Real tmin, Real tmax, ShapeHit* hit) const {
    if (!traceable(ray)) return false;
#if SNELL_X86_DISPATCH
    if (avx2_) return traverse_avx2<false>(ray, tmin, tmax, hit);
#endif
    return traverse<false, OneAtATime>(ray, tmin, tmax, hit);
}

bool Grid::occluded(const Ray& ray, Real tmin, Real tmax) const {
    if (!traceable(ray)) return false;
    ShapeHit h;
#if SNELL_X86_DISPATCH
    if (avx2_) return traverse_avx2<true>(ray, tmin, tmax, &h);
#endif
    return traverse<true, OneAtATime>(ray, tmin, tmax, &h);
}

}  // namespace snell
