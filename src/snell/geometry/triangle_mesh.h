#pragma once

#include <array>
#include <optional>
#include <vector>

#include "snell/geometry/shape.h"

namespace snell {

// What a mesh file or an inline mesh provides, in object space.
struct MeshData {
    std::vector<Point3> positions;
    std::vector<Normal3> normals;  // empty, or one per position
    std::vector<Point2> uvs;       // empty, or one per position
    // Empty, or one per position: a tangent (x, y, z) along increasing u, and w = +-1,
    // the side of the bitangent cross(n, t) * w (glTF's TANGENT, MikkTSpace's).
    std::vector<std::array<double, 4>> tangents;
    // Without uvs: each triangle's corners take these (pbrt-v4's (0,0), (1,0), (1,1));
    // unset: the barycentrics (b1, b2).
    std::optional<std::array<Point2, 3>> corner_uvs;
    std::vector<std::array<uint32_t, 3>> indices;
    // Optional per-face materials (OBJ's usemtl): an index into `materials` per face.
    std::vector<uint32_t> face_material;
    std::vector<const Material*> materials;
};

// Area-weighted vertex normals, for `smooth: true` on a mesh without normals.
std::vector<Normal3> compute_vertex_normals(const MeshData& mesh);

// Triangle mesh flattened to world space at load (exact for every affine map), with the
// world positions rounded to float: the accelerators store triangles as float and test
// them in double, and rounding here makes both see the same triangles. One primitive per
// triangle. Smooth shading interpolates the vertex normals when present.
class TriangleMesh final : public Shape {
  public:
    TriangleMesh(const Transform& world_from_object, MeshData data);
    const char* type_name() const override { return "mesh"; }
    uint32_t primitive_count() const override {
        return static_cast<uint32_t>(indices_.size());
    }
    Bounds3 bounds(uint32_t prim) const override;
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    bool flat() const override { return true; }
    // Closed when every edge is shared by exactly two triangles (a CSG child then).
    bool closed() const override { return closed_; }
    uint64_t triangle_count() const override { return indices_.size(); }
    // A cut-out triangle is no plain triangle: the accelerators then ask intersect(),
    // which consults its mask.
    bool triangle(uint32_t prim, Point3* v) const override {
        if (masked_ && mask_of(prim)) return false;
        for (int k = 0; k < 3; ++k) v[k] = positions_[indices_[prim][k]];
        return true;
    }
    // Cut-outs: a mask per material slot (null: solid) and one for the faces that take
    // the mesh's own material.
    void set_masks(std::vector<const SurfaceMask*> per_slot, const SurfaceMask* own);
    const SurfaceMask* mask_of(uint32_t prim) const {
        if (face_material_.empty() || face_material_[prim] >= masks_.size())
            return own_mask_;
        return masks_[face_material_[prim]];
    }

    Real area(uint32_t prim) const override;
    std::optional<ShapeSample> sample_area(uint32_t prim, Point2 u) const override;
    Real pdf_area(uint32_t prim, const IsectPoint&) const override {
        return 1 / area(prim);
    }
    // Uniform over the spherical triangle the triangle subtends at ref (Arvo 1995, as
    // pbrt-v4's Triangle::Sample): light from a large nearby triangle arrives with far
    // less variance than by area. Very small and very large solid angles sample by area.
    std::optional<ShapeSample> sample_toward(uint32_t prim, const Point3& ref,
                                             Point2 u) const override;
    Real pdf_toward(uint32_t prim, const Point3& ref, const Vector3& wi,
                    const IsectPoint& on_shape) const override;
    // The material of one triangle (per-face materials from an OBJ's MTL).
    const Material* material_of(uint32_t prim) const {
        const Material* m =
            face_material_.empty() ? material : materials_[face_material_[prim]];
        return m ? m : material;
    }

    const std::vector<Point3>& positions() const { return positions_; }
    const std::vector<std::array<uint32_t, 3>>& indices() const { return indices_; }

  private:
    // The record at barycentrics (b1, b2) of a triangle.
    void fill_at(uint32_t prim, Real b1, Real b2, IsectPoint* isect) const;
    // Whether every undirected edge of `faces` belongs to exactly two of them.
    static bool is_closed(const std::vector<std::array<uint32_t, 3>>& faces,
                          size_t vertices);
    Transform object_from_world_;
    std::vector<Point3> positions_;
    std::vector<Normal3> normals_;
    std::vector<std::array<float, 4>> tangents_;  // world space; w: the bitangent's side
    std::vector<Point2> uvs_;
    std::optional<std::array<Point2, 3>> corner_uvs_;
    std::vector<std::array<uint32_t, 3>> indices_;
    std::vector<uint32_t> face_material_;
    std::vector<const Material*> materials_;
    std::vector<const SurfaceMask*> masks_;
    const SurfaceMask* own_mask_ = nullptr;
    bool masked_ = false;
    Real extent_ = 0;
    bool closed_ = false;
    bool flip_ = false;  // a mirroring transform: the winding's normal is negated
};

}  // namespace snell
