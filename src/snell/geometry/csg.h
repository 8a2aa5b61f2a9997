// Constructive solid geometry (slides 59-67). Each child reports every point where the
// ray's line crosses its surface; the points are merged in order, classified IN, OUT or
// SURFACE by the node's operation on the children's inside states, and only SURFACE
// points go up the tree (a CSG node is itself a child of its parent). The visible surface
// keeps its child's material; the surfaces a difference cuts out turn their normals to
// point out of the result.
#pragma once

#include <memory>
#include <vector>

#include "snell/accel/aggregate.h"
#include "snell/accel/box_tree.h"
#include "snell/geometry/shape.h"

namespace snell {

enum class CsgOp { kUnion, kIntersection, kDifference };

// One point where a line crosses a solid's surface.
struct Crossing {
    Real t;
    ShapeHit hit;       // the surface, as its shape reported it (shape = child index)
    bool flip = false;  // the result's outward normal is the surface's inward one
};

class Csg final : public Shape {
  public:
    // children: closed solids (Shape::closed); their ids are their indices here.
    Csg(CsgOp op, std::vector<std::unique_ptr<Shape>> children);
    const char* type_name() const override { return "csg"; }
    Bounds3 bounds(uint32_t) const override { return bounds_; }
    bool intersect(const Ray& ray, uint32_t prim, Real tmin, Real tmax,
                   ShapeHit* hit) const override;
    void fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const override;
    uint64_t triangle_count() const override;
    bool closed() const override { return true; }

    // Every crossing of the whole line o + t d by the result, in order; *inside_start
    // says whether the line starts (t = -inf) inside.
    void crossings(const Ray& ray, std::vector<Crossing>* out, bool* inside_start) const;

  private:
    struct Child {
        std::unique_ptr<Shape> shape;
        std::unique_ptr<Aggregate> accel;  // over a mesh's triangles
        const Csg* csg = nullptr;          // set when the child is a CSG node
        Bounds3 bounds;
        bool unbounded = false;
    };
    void child_crossings(const Child& c, const Ray& ray, std::vector<Crossing>* out,
                         bool* inside_start) const;
    bool combine(size_t inside, bool first_inside) const;
    // The bounded children whose boxes the line crosses (through a tree over their
    // boxes, so that a node with a thousand children tests a few), and the unbounded.
    void children_on_line(const Ray& ray, std::vector<uint32_t>* out) const;

    BoxTree tree_;
    std::vector<uint32_t> tree_ids_, unbounded_ids_;  // tree index -> child, unbounded

    struct Scratch {
        std::vector<Crossing> all, mine;
        std::vector<uint32_t> on_line;
        std::vector<char> inside;
    };

    CsgOp op_;
    std::vector<Child> children_;
    std::vector<const Shape*> ptrs_;
    Bounds3 bounds_;
};

}  // namespace snell
