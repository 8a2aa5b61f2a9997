// Loop subdivision surfaces (Loop 1987), as pbrt-v4's `loopsubdiv` shape refines them:
// each level splits every triangle into four, placing new edge points at 3/8 of the
// edge's ends plus 1/8 of the opposite corners and moving old vertices by Loop's weights
// (beta = 3/16 at valence 3, 3 / (8 n) otherwise); boundary (and non-manifold) edges
// follow the boundary curve's cubic B-spline rules (1/2 and 1/2; 3/4 and 1/8, 1/8).
// After the last level every vertex moves to its limit position on the surface.
#pragma once

#include "snell/geometry/triangle_mesh.h"

namespace snell {

// The mesh refined `levels` times and pushed to the limit surface, with the limit
// surface's normals (from the tangent masks of each vertex's one-ring, as pbrt-v4
// computes them). Per-face materials pass to the four children; uvs and normals of the
// control mesh are dropped, as pbrt-v4 drops them.
MeshData loop_subdivide(const MeshData& control, int levels);

}  // namespace snell
