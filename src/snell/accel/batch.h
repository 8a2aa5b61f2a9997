// Four primitives tested at once. Triangles go through the watertight test of
// geometry/triangle.h in four double lanes (AVX2, or GCC vector types that compile to
// pairs of SSE2 operations on a baseline CPU), operation for operation the same as the
// scalar test, so a lane gives exactly the scalar answer and t and every accelerator
// still agrees with `none` bit for bit. AVX2 code is compiled beside the baseline code
// and chosen at run time (see cpu.h), so one binary runs on every x86-64 CPU.
#pragma once

#include <bit>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "snell/accel/aggregate.h"

#if defined(__x86_64__) && defined(__GNUC__)
#define SNELL_X86_DISPATCH 1
#include <immintrin.h>
#else
#define SNELL_X86_DISPATCH 0
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#endif

namespace snell {

// Four primitives as the batched tests read them: triangle vertices by [vertex][axis]
// [lane], so that one load gives one coordinate of all four; other primitives (lanes in
// `others`) go through their Shape. Unused lanes hold a degenerate triangle, never hit.
struct alignas(64) Batch {
    float v[3][3][4];
    uint32_t shape[4], prim[4];
    uint32_t others;  // lanes that are not triangles
    uint32_t lanes;   // lanes in use
};
static_assert(sizeof(Batch) == 192);

// Fills lane `lane` of b with p.
inline void set_lane(Batch* b, int lane, const FlatPrim& p) {
    b->shape[lane] = p.shape;
    b->prim[lane] = p.prim;
    b->lanes |= 1u << lane;
    if (!p.is_triangle) {
        b->others |= 1u << lane;
        return;
    }
    for (int a = 0; a < 3; ++a) {
        b->v[0][a][lane] = p.v0[a];
        b->v[1][a][lane] = p.v1[a];
        b->v[2][a][lane] = p.v2[a];
    }
}

// Packs n <= 4 flat primitives into a batch. A FlatPrim's three 16-byte rows are
// (v0, shape), (v1, prim), (v2, is_triangle): transposing the rows of four primitives
// gives the batch's coordinate rows directly.
inline void gather(const FlatPrim* const* p, int n, Batch* b) {
#ifdef __SSE2__
    static_assert(offsetof(FlatPrim, v1) == 16 && offsetof(FlatPrim, v2) == 32);
    const __m128 zero = _mm_setzero_ps();
    __m128 flags = zero;
    for (int row = 0; row < 3; ++row) {
        __m128 r[4];
        for (int k = 0; k < 4; ++k)
            r[k] = k < n ? _mm_load_ps(reinterpret_cast<const float*>(p[k]) + 4 * row)
                         : zero;
        _MM_TRANSPOSE4_PS(r[0], r[1], r[2], r[3]);
        for (int a = 0; a < 3; ++a) _mm_store_ps(b->v[row][a], r[a]);
        if (row == 0) _mm_store_ps(reinterpret_cast<float*>(b->shape), r[3]);
        if (row == 1) _mm_store_ps(reinterpret_cast<float*>(b->prim), r[3]);
        if (row == 2) flags = r[3];
    }
    b->lanes = (1u << n) - 1;
    unsigned not_triangle = static_cast<unsigned>(_mm_movemask_ps(
        _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_castps_si128(flags), _mm_setzero_si128()))));
    b->others = not_triangle & b->lanes;
#else
    *b = Batch{};
    for (int k = 0; k < n; ++k) set_lane(b, k, *p[k]);
#endif
}

// What a batched triangle test leaves per lane: t, and the two edge functions and their
// sum from which the scalar test takes the barycentrics (b1 = v / det, b2 = w / det), so
// the lane kept needs no second test.
struct LaneHits {
    alignas(32) Real t[4];
    alignas(32) Real v[4];
    alignas(32) Real w[4];
    alignas(32) Real det[4];
};

// The ways of testing primitives: one at a time (test_primitive), or in batches whose
// triangles go through the baseline (vector types) or the AVX2 test.
struct OneAtATime {};

// The watertight test of intersect_triangle on four triangles at once, in GCC's vector
// types: four double lanes, compiled as pairs of SSE2 operations on a baseline x86-64 CPU
// (or as the target's own SIMD elsewhere), again with the scalar test's operations in its
// order.
typedef double Double4 __attribute__((vector_size(32)));
typedef float Float4 __attribute__((vector_size(16)));
typedef long long Mask4 __attribute__((vector_size(32)));

struct BaselineTriangles {
    static unsigned triangles(const float (&v)[3][3][4], unsigned lanes,
                              const TriangleRay& r, Real tmin, Real limit, LaneHits* h) {
        const Double4 zero = {0, 0, 0, 0};
        const Double4 ox = zero + r.origin[r.kx], oy = zero + r.origin[r.ky],
                      oz = zero + r.origin[r.kz];
        Double4 X[3], Y[3], Z[3];
        for (int i = 0; i < 3; ++i) {
            Float4 fx, fy, fz;
            std::memcpy(&fx, v[i][r.kx], sizeof fx);
            std::memcpy(&fy, v[i][r.ky], sizeof fy);
            std::memcpy(&fz, v[i][r.kz], sizeof fz);
            Double4 x = __builtin_convertvector(fx, Double4) - ox,
                    y = __builtin_convertvector(fy, Double4) - oy;
            Z[i] = __builtin_convertvector(fz, Double4) - oz;
            X[i] = x - r.sx * Z[i];
            Y[i] = y - r.sy * Z[i];
        }
        Double4 u = X[2] * Y[1] - Y[2] * X[1];
        Double4 w0 = X[0] * Y[2] - Y[0] * X[2];
        Double4 w1 = X[1] * Y[0] - Y[1] * X[0];
        Mask4 neg = (u < zero) | (w0 < zero) | (w1 < zero);
        Mask4 pos = (u > zero) | (w0 > zero) | (w1 > zero);
        Double4 det = (u + w0) + w1;
        // det != 0 is true for a NaN det, as in the scalar test; its NaN t fails below.
        Mask4 ok = ~(neg & pos) & (det != zero);
        unsigned edges = 0;
        for (int l = 0; l < 4; ++l) edges |= unsigned(ok[l] != 0) << l;
        if ((edges & lanes) == 0) return 0;  // missed on the edge functions alone
        Double4 tt = ((u * r.sz * Z[0] + w0 * r.sz * Z[1]) + w1 * r.sz * Z[2]) / det;
        ok &= (tt > zero + tmin) & (tt < zero + limit);
        std::memcpy(h->t, &tt, sizeof tt);
        std::memcpy(h->v, &w0, sizeof w0);
        std::memcpy(h->w, &w1, sizeof w1);
        std::memcpy(h->det, &det, sizeof det);
        unsigned mask = 0;
        for (int l = 0; l < 4; ++l) mask |= unsigned(ok[l] != 0) << l;
        return mask & lanes;
    }
};

#if SNELL_X86_DISPATCH
// The same in four AVX2 lanes. No FMA, no reordering: each figure is computed as
// intersect_triangle computes it.
struct Avx2Triangles {
    [[gnu::target("avx2")]] static unsigned triangles(const float (&v)[3][3][4],
                                                      unsigned lanes,
                                                      const TriangleRay& r, Real tmin,
                                                      Real limit, LaneHits* h) {
        const __m256d ox = _mm256_set1_pd(r.origin[r.kx]),
                      oy = _mm256_set1_pd(r.origin[r.ky]),
                      oz = _mm256_set1_pd(r.origin[r.kz]);
        const __m256d sx = _mm256_set1_pd(r.sx), sy = _mm256_set1_pd(r.sy),
                      sz = _mm256_set1_pd(r.sz);
        __m256d X[3], Y[3], Z[3];
        for (int i = 0; i < 3; ++i) {
            __m256d x = _mm256_sub_pd(_mm256_cvtps_pd(_mm_load_ps(v[i][r.kx])), ox);
            __m256d y = _mm256_sub_pd(_mm256_cvtps_pd(_mm_load_ps(v[i][r.ky])), oy);
            Z[i] = _mm256_sub_pd(_mm256_cvtps_pd(_mm_load_ps(v[i][r.kz])), oz);
            X[i] = _mm256_sub_pd(x, _mm256_mul_pd(sx, Z[i]));
            Y[i] = _mm256_sub_pd(y, _mm256_mul_pd(sy, Z[i]));
        }
        __m256d u = _mm256_sub_pd(_mm256_mul_pd(X[2], Y[1]), _mm256_mul_pd(Y[2], X[1]));
        __m256d w0 = _mm256_sub_pd(_mm256_mul_pd(X[0], Y[2]), _mm256_mul_pd(Y[0], X[2]));
        __m256d w1 = _mm256_sub_pd(_mm256_mul_pd(X[1], Y[0]), _mm256_mul_pd(Y[1], X[0]));
        const __m256d zero = _mm256_setzero_pd();
        __m256d neg = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(u, zero, _CMP_LT_OQ),
                                                _mm256_cmp_pd(w0, zero, _CMP_LT_OQ)),
                                   _mm256_cmp_pd(w1, zero, _CMP_LT_OQ));
        __m256d pos = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(u, zero, _CMP_GT_OQ),
                                                _mm256_cmp_pd(w0, zero, _CMP_GT_OQ)),
                                   _mm256_cmp_pd(w1, zero, _CMP_GT_OQ));
        __m256d det = _mm256_add_pd(_mm256_add_pd(u, w0), w1);
        // A NaN det passes here as in the scalar test, and its NaN t fails below.
        __m256d ok = _mm256_andnot_pd(_mm256_and_pd(neg, pos),
                                      _mm256_cmp_pd(det, zero, _CMP_NEQ_UQ));
        // Most batches miss on the edge functions alone: skip the distance and its
        // division then.
        if ((unsigned(_mm256_movemask_pd(ok)) & lanes) == 0) return 0;
        __m256d num =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(u, sz), Z[0]),
                                        _mm256_mul_pd(_mm256_mul_pd(w0, sz), Z[1])),
                          _mm256_mul_pd(_mm256_mul_pd(w1, sz), Z[2]));
        __m256d tt = _mm256_div_pd(num, det);
        ok = _mm256_and_pd(ok, _mm256_cmp_pd(tt, _mm256_set1_pd(tmin), _CMP_GT_OQ));
        ok = _mm256_and_pd(ok, _mm256_cmp_pd(tt, _mm256_set1_pd(limit), _CMP_LT_OQ));
        _mm256_store_pd(h->t, tt);
        _mm256_store_pd(h->v, w0);
        _mm256_store_pd(h->w, w1);
        _mm256_store_pd(h->det, det);
        return unsigned(_mm256_movemask_pd(ok)) & lanes;
    }
};
#endif

// Tests a batch: the closest hit (narrowing *tmax) or any hit, with the rules of
// test_primitive (the skipped shape, the flat primitive a ray leaves) and of consider
// (equal t goes to the lower id). `found` says whether *hit holds a hit already; returns
// whether this batch gave one (for an any-hit query: whether it hit).
template <bool kAnyHit, class Isa>
[[gnu::always_inline]] inline bool test_batch(const std::vector<const Shape*>& shapes,
                                              const Batch& b, const RayContext& rc,
                                              Real tmin, Real* tmax, ShapeHit* hit,
                                              bool found) {
    const Ray& ray = rc.ray;
    // Lanes of the skipped shape, or of the primitive the ray leaves.
#ifdef __SSE2__
    __m128i sh = _mm_load_si128(reinterpret_cast<const __m128i*>(b.shape));
    __m128i pr = _mm_load_si128(reinterpret_cast<const __m128i*>(b.prim));
    __m128i skip = _mm_or_si128(
        _mm_cmpeq_epi32(sh, _mm_set1_epi32(static_cast<int>(ray.skip_shape))),
        _mm_and_si128(
            _mm_cmpeq_epi32(sh, _mm_set1_epi32(static_cast<int>(ray.origin_shape))),
            _mm_cmpeq_epi32(pr, _mm_set1_epi32(static_cast<int>(ray.origin_prim)))));
    unsigned skipped = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(skip)));
#else
    unsigned skipped = 0;
    for (int l = 0; l < 4; ++l)
        if (b.shape[l] == ray.skip_shape ||
            (b.shape[l] == ray.origin_shape && b.prim[l] == ray.origin_prim))
            skipped |= 1u << l;
#endif
    // A primitive the ray leaves is skipped only if it is flat (a triangle always is).
    for (unsigned m = skipped & b.others; m != 0; m &= m - 1) {
        int l = std::countr_zero(m);
        if (b.shape[l] != ray.skip_shape && !shapes[b.shape[l]]->flat())
            skipped &= ~(1u << l);
    }
    unsigned live = b.lanes & ~skipped;
    bool any = false;
    if (unsigned tris = live & ~b.others) {
        LaneHits lh;
        const Real* t = lh.t;
        Real limit = !kAnyHit && found ? next_up(*tmax) : *tmax;
        unsigned m = Isa::triangles(b.v, tris, rc.tri, tmin, limit, &lh);
        if (kAnyHit) {
            if (m != 0) return true;
        } else {
            for (; m != 0; m &= m - 1) {
                int l = std::countr_zero(m);
                if (found && (t[l] > *tmax ||
                              (t[l] == *tmax &&
                               (b.shape[l] > hit->shape ||
                                (b.shape[l] == hit->shape && b.prim[l] > hit->prim)))))
                    continue;
                // The barycentrics as the scalar test divides them.
                hit->t = t[l];
                hit->u = lh.v[l] / lh.det[l];
                hit->v = lh.w[l] / lh.det[l];
                hit->shape = b.shape[l];
                hit->prim = b.prim[l];
                hit->depth = 0;
                *tmax = t[l];
                found = any = true;
            }
        }
    }
    for (unsigned m = live & b.others; m != 0; m &= m - 1) {
        int l = std::countr_zero(m);
        FlatPrim p{};
        p.shape = b.shape[l];
        p.prim = b.prim[l];
        if (kAnyHit) {
            ShapeHit h;
            if (test_primitive(shapes, p, rc, tmin, *tmax, &h)) return true;
        } else if (consider(shapes, p, rc, tmin, tmax, hit, found)) {
            found = any = true;
        }
    }
    return any;
}

// Collects the candidates one cell or leaf offers and tests them four at a time, or one
// at a time with OneAtATime. add() and finish() return true when an any-hit query has
// its answer; `found` is the closest-hit search's state.
template <bool kAnyHit, class Isa>
class Candidates {
  public:
    Candidates(const std::vector<const Shape*>& shapes, const RayContext& rc, Real tmin,
               Real* tmax, ShapeHit* hit, bool* found)
        : shapes_(shapes), rc_(rc), tmin_(tmin), tmax_(tmax), hit_(hit), found_(found) {}

    [[gnu::always_inline]] bool add(const FlatPrim* p) {
        if constexpr (std::is_same_v<Isa, OneAtATime>) {
            if (!test_primitives<kAnyHit>(shapes_, p, 1, rc_, tmin_, tmax_, hit_,
                                          *found_))
                return false;
            *found_ = true;
            return kAnyHit;
        } else {
            cand_[n_++] = p;
            return n_ == 4 ? finish() : false;
        }
    }

    [[gnu::always_inline]] bool finish() {
        if constexpr (!std::is_same_v<Isa, OneAtATime>) {
            if (n_ == 0) return false;
            Batch b;
            gather(cand_, n_, &b);
            n_ = 0;
            if (!test_batch<kAnyHit, Isa>(shapes_, b, rc_, tmin_, tmax_, hit_, *found_))
                return false;
            *found_ = true;
            return kAnyHit;
        }
        return false;
    }

  private:
    const std::vector<const Shape*>& shapes_;
    const RayContext& rc_;
    Real tmin_;
    Real* tmax_;
    ShapeHit* hit_;
    bool* found_;
    const FlatPrim* cand_[4];
    int n_ = 0;
};

}  // namespace snell
