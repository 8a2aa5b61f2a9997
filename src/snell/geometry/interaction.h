// The cheap hit record an accelerator keeps while searching, and the full surface record
// (the chapter's IsectPoint, slide 30) filled once for the closest hit.
#pragma once

#include <cstdint>

#include "snell/math/ray.h"
#include "snell/math/vector.h"

namespace snell {

class Material;

// What a search keeps: enough to find the surface again, nothing more.
struct ShapeHit {
    Real t = kInfinity;
    Real u = 0, v = 0;  // barycentrics of vertices 1 and 2 for triangles; a part id
                        // or local parameters for analytic shapes
    uint32_t shape = kNoShape;  // index in the scene's shape table
    uint32_t prim = 0;          // primitive inside the shape (triangle index)
};

// The full record of the closest hit.
struct IsectPoint {
    Real t = kInfinity;
    Point3 point;              // world space, on the surface
    Normal3 normal;            // unit shading normal (interpolated for smooth meshes)
    Normal3 geometric_normal;  // unit; points out of closed solids
    Point3 object_point;       // the hit in the object's own frame (3D textures)
    Point2 uv;                 // surface parameterization
    Real barycentric[3] = {1, 0, 0};
    uint32_t shape = kNoShape;  // the primitive: shape and index inside it
    uint32_t prim = 0;
    const Material* material = nullptr;
    Real error = 0;           // scale of the rounding error in `point`: offsets exceed it
    uint64_t object_key = 0;  // identifies the object across instances (media tracking)
};

}  // namespace snell
