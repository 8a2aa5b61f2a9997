#pragma once

#include <array>
#include <vector>

#include "snell/geometry/shape.h"

namespace snell {

// Control net of a bicubic Bezier patch: p[4 * i + j] is row i (the v direction),
// column j (the u direction).
using BezierNet = std::array<Point3, 16>;

// Bicubic Bezier patches, intersected directly, never tessellated. Each patch is split
// (de Casteljau) into a grid of sub-patches whose control nets bound them (convex hull),
// and each sub-patch is a primitive the accelerators see. A ray meets a sub-patch by
// subdivision and Newton's method: the sub-patch's net is expressed in the ray's frame
// (the distances to two planes that contain the ray, and the ray parameter), halved in
// u and v while some part's net may still straddle the ray (Nishita et al. 1990's
// hull test, without the clipping), and in each part that does, down to 1/8 of the
// sub-patch, Newton's method on the two planes (Martin et al. 2000) runs from its
// centre; a root counts when it lies in that part's domain (give or take rounding, so
// a root on a shared border is found by both sides, never by neither), and the
// nearest root wins: a ray that crosses a curled sub-patch twice sees the near side.
// Control points are transformed to world space once (Bezier patches are affine
// invariant). Normals are Su x Sv; uv are the patch's own parameters.
class BezierPatches final : public Shape {
  public:
    // `split`: sub-patches per side of each patch.
    BezierPatches(const Transform& world_from_object,
                  const std::vector<BezierNet>& patches, int split = 8);
    const char* type_name() const override { return "bezier_patches"; }
    uint32_t primitive_count() const override {
        return static_cast<uint32_t>(leaves_.size());
    }
    Bounds3 bounds(uint32_t prim) const override { return leaves_[prim].box; }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    size_t patch_count() const { return patches_.size(); }

    // Point and partial derivatives of patch k at (u, v).
    Point3 eval(size_t k, Real u, Real v, Vector3* su = nullptr,
                Vector3* sv = nullptr) const;

  private:
    struct Leaf {
        Bounds3 box;
        uint32_t patch;
        Real u0, u1, v0, v1;
        BezierNet net;  // the sub-patch's own control net, world space
    };
    // Newton's method on patch `k` from (u, v), for a root of the planes (n1, d1) and
    // (n2, d2) inside [u0, u1] x [v0, v1] (give or take rounding).
    bool newton(uint32_t k, Vector3 n1, Real d1, Vector3 n2, Real d2, Real tol, Real u0,
                Real u1, Real v0, Real v1, Real* u, Real* v) const;
    Transform object_from_world_;
    std::vector<BezierNet> patches_;  // world space
    std::vector<Leaf> leaves_;
    Real extent_ = 0;
};

}  // namespace snell
