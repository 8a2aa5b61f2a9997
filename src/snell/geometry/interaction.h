// The cheap hit record an accelerator keeps while searching, and the full surface record
// (the chapter's IsectPoint, slide 30) filled once for the closest hit.
#pragma once

#include <cstdint>

#include "snell/math/ray.h"
#include "snell/math/vector.h"

namespace snell {

class Material;

// Instances nest at most this deep in a hit's path; the scene builder flattens deeper
// levels (their bounding volumes go, the geometry stays).
constexpr int kMaxInstanceDepth = 8;

// What a search keeps: enough to find the surface again, nothing more. A hit inside an
// instance carries its path, as Embree's instID stack does: `shape`/`prim` name the
// primitive at this level (the instance), and inner[0..depth) the primitive one level
// down, two levels down, and so on to the surface itself, so that filling the record
// never searches the prototype again.
struct ShapeHit {
    Real t = kInfinity;
    Real u = 0, v = 0;  // barycentrics of vertices 1 and 2 for triangles; a part id
                        // or local parameters for analytic shapes
    uint32_t shape = kNoShape;  // index in the shape table of this level
    uint32_t prim = 0;          // primitive inside the shape (triangle index)
    uint32_t depth = 0;         // levels of instances below this one
    struct Level {
        uint32_t shape, prim;
    };
    Level inner[kMaxInstanceDepth];  // valid up to depth; left uninitialized

    // The hit one level down (inside the instance this one names).
    ShapeHit below() const {
        ShapeHit h;
        h.t = t, h.u = u, h.v = v;
        h.shape = inner[0].shape, h.prim = inner[0].prim;
        h.depth = depth - 1;
        for (uint32_t i = 1; i < depth; ++i) h.inner[i - 1] = inner[i];
        return h;
    }
    // Makes this the hit of an instance whose prototype reported `h`.
    void push(const ShapeHit& h) {
        t = h.t, u = h.u, v = h.v;
        depth = h.depth + 1;
        inner[0] = {h.shape, h.prim};
        for (uint32_t i = 0; i < h.depth; ++i) inner[i + 1] = h.inner[i];
    }
};

// The full record of the closest hit.
struct IsectPoint {
    Real t = kInfinity;
    Point3 point;              // world space, on the surface
    Normal3 normal;            // unit shading normal (interpolated for smooth meshes)
    Normal3 geometric_normal;  // unit; points out of closed solids
    // Partial derivatives of the point with respect to (u, v); they orient the shading
    // frame (anisotropic roughness, normal maps). Zero where a shape has none: any frame
    // about the normal is then used.
    Vector3 dpdu, dpdv;
    Point3 object_point;  // the hit in the object's own frame (3D textures)
    Point2 uv;            // surface parameterization
    Real barycentric[3] = {1, 0, 0};
    uint32_t shape = kNoShape;  // the primitive: shape and index inside it
    uint32_t prim = 0;
    const Material* material = nullptr;
    const Medium* interior = nullptr;  // the medium filling the object hit, if any
    Real error = 0;  // scale of the rounding error in `point`: offsets exceed it
    // Where shadow rays leaving on the shading normal's side start, relative to `point`:
    // on a smooth triangle, the lift onto the surface its vertex normals describe
    // (Hanika 2021); zero elsewhere. RenderOptions::terminator_offset switches it off.
    Vector3 terminator_offset;
    uint64_t object_key = 0;  // identifies the object across instances (media tracking)
};

}  // namespace snell
