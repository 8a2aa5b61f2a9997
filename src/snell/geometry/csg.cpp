#include "snell/geometry/csg.h"

#include <algorithm>
#include <deque>

#include "snell/geometry/plane.h"

namespace snell {

Csg::Csg(CsgOp op, std::vector<std::unique_ptr<Shape>> children) : op_(op) {
    for (size_t i = 0; i < children.size(); ++i) {
        Child c;
        c.shape = std::move(children[i]);
        c.shape->id = static_cast<uint32_t>(i);
        ptrs_.push_back(c.shape.get());
        children_.push_back(std::move(c));
    }
    bool first = true;
    for (Child& c : children_) {
        c.csg = dynamic_cast<const Csg*>(c.shape.get());
        if (c.shape->primitive_count() > 1) {
            // A BVH over this child alone; aggregates index shapes by id, so the table
            // holds this child at its own index and nothing else.
            std::vector<const Shape*> one(ptrs_.size(), nullptr);
            one[c.shape->id] = c.shape.get();
            c.accel = make_aggregate("bvh", one);
        }
        for (uint32_t p = 0; p < c.shape->primitive_count(); ++p) {
            Bounds3 b = c.shape->bounds(p);
            if (!b.is_finite()) c.unbounded = true;
            c.bounds.extend(b);
        }
        if (c.unbounded)
            c.bounds = Bounds3({-kInfinity, -kInfinity, -kInfinity},
                               {kInfinity, kInfinity, kInfinity});
        // The node's bounds: union of all, common part of all, or the first child's.
        if (op_ == CsgOp::kUnion || first) {
            bounds_ = first ? c.bounds : unite(bounds_, c.bounds);
        } else if (op_ == CsgOp::kIntersection) {
            bounds_.lo = max(bounds_.lo, c.bounds.lo);
            bounds_.hi = min(bounds_.hi, c.bounds.hi);
        }
        first = false;
    }
    std::vector<Bounds3> boxes;
    for (uint32_t i = 0; i < children_.size(); ++i) {
        if (children_[i].unbounded) {
            unbounded_ids_.push_back(i);
        } else {
            tree_ids_.push_back(i);
            boxes.push_back(children_[i].bounds);
        }
    }
    tree_ = BoxTree(std::move(boxes));
}

void Csg::children_on_line(const Ray& ray, std::vector<uint32_t>* out) const {
    out->assign(unbounded_ids_.begin(), unbounded_ids_.end());
    size_t first = out->size();
    tree_.query(ray, -kInfinity, kInfinity, out);
    for (size_t i = first; i < out->size(); ++i) (*out)[i] = tree_ids_[(*out)[i]];
}

uint64_t Csg::triangle_count() const {
    uint64_t n = 0;
    for (const Child& c : children_) n += c.shape->triangle_count();
    return n;
}

void Csg::child_crossings(const Child& c, const Ray& ray, std::vector<Crossing>* out,
                          bool* inside_start) const {
    if (c.csg) {
        c.csg->crossings(ray, out, inside_start);
        // The inner node fills (and flips) its own surfaces; here they are the child's.
        for (Crossing& x : *out)
            x.hit.shape = c.shape->id, x.hit.prim = 0, x.flip = false;
        return;
    }
    *inside_start = false;
    if (c.unbounded) {
        // A plane bounds the half-space behind its normal: a line running along the
        // normal starts inside it.
        ShapeHit h;
        if (c.shape->intersect(ray, 0, -kInfinity, kInfinity, &h)) {
            IsectPoint i;
            c.shape->fill(ray, h, &i);
            *inside_start = dot(ray.direction, i.geometric_normal) > 0;
            h.shape = c.shape->id;
            out->push_back({h.t, h});
        } else if (auto* plane = dynamic_cast<const Plane*>(c.shape.get())) {
            // Parallel to the plane: inside or outside all along.
            *inside_start = plane->behind(ray.origin);
        }
        return;
    }
    // Every surface point along the line, from -inf: each search starts just past the
    // previous point. A closed surface alternates entry and exit (crossing parity); two
    // triangles sharing the edge a ray passes through report one point, as they should.
    if (!c.accel) {
        std::vector<ShapeHit> hits;
        c.shape->surface_points(ray, &hits);
        for (ShapeHit& h : hits) {
            h.shape = c.shape->id;
            out->push_back({h.t, h});
        }
        return;
    }
    Real tmin = -kInfinity;
    for (int guard = 0; guard < 4096; ++guard) {
        ShapeHit h;
        if (!c.accel->intersect(ray, tmin, kInfinity, &h)) break;
        h.shape = c.shape->id;
        out->push_back({h.t, h});
        tmin = h.t;
    }
}

// The operation on the children's inside states, from how many are inside and whether
// the first is: O(1) per point, whatever the number of children.
bool Csg::combine(size_t inside, bool first_inside) const {
    switch (op_) {
        case CsgOp::kUnion:
            return inside > 0;
        case CsgOp::kIntersection:
            return inside == children_.size();
        case CsgOp::kDifference:
            return first_inside && inside == 1;
    }
    return false;
}

void Csg::crossings(const Ray& ray, std::vector<Crossing>* out,
                    bool* inside_start) const {
    out->clear();
    // Children whose boxes the line misses are outside all along it.
    // Scratch per thread and nesting level (nodes nest), so that no ray allocates once
    // the buffers are warm.
    thread_local std::deque<Scratch> pool;  // growing a deque keeps outer levels in place
    thread_local size_t level = 0;
    if (pool.size() <= level) pool.resize(level + 1);
    Scratch& sc = pool[level];
    struct Up {
        size_t& l;
        ~Up() { --l; }
    } up{++level};
    std::vector<Crossing>& all = sc.all;
    std::vector<Crossing>& mine = sc.mine;
    std::vector<uint32_t>& on_line = sc.on_line;
    std::vector<char>& inside = sc.inside;
    all.clear();
    children_on_line(ray, &on_line);
    inside.assign(children_.size(), 0);
    size_t count = 0;
    for (uint32_t i : on_line) {
        mine.clear();
        bool start = false;
        child_crossings(children_[i], ray, &mine, &start);
        inside[i] = start;
        count += start;
        all.insert(all.end(), mine.begin(), mine.end());
    }
    std::sort(all.begin(), all.end(), [](const Crossing& a, const Crossing& b) {
        return a.t < b.t || (a.t == b.t && a.hit.shape < b.hit.shape);
    });
    bool state = combine(count, inside[0]);
    *inside_start = state;
    // Points at one t are applied together before classifying (A u A, A - A).
    for (size_t i = 0; i < all.size();) {
        size_t j = i, before = count;
        bool first_before = inside[0];
        while (j < all.size() && all[j].t == all[i].t) {
            char& in = inside[all[j].hit.shape];
            count += in ? -1 : 1;
            in ^= 1;
            ++j;
        }
        bool now = combine(count, inside[0]);
        if (now != state) {
            // SURFACE: the result's boundary. Of the points at this t, the surface is the
            // first whose change alone changes the result.
            size_t pick = i;
            for (size_t k = i; k < j; ++k) {
                uint32_t c = all[k].hit.shape;
                // State of child c before this group: toggled back by its own points.
                size_t own = 0;
                for (size_t m = i; m < j; ++m) own += all[m].hit.shape == c;
                bool c_before = (own % 2) ? !inside[c] : inside[c];
                size_t n = before + (c_before ? -1 : 1);
                bool first = c == 0 ? !c_before : first_before;
                if (combine(n, first) != state) {
                    pick = k;
                    break;
                }
            }
            Crossing x = all[pick];
            // A subtracted child's surface faces into the result: flip its normal.
            bool subtracted = op_ == CsgOp::kDifference && x.hit.shape != 0;
            x.flip = x.flip != subtracted;
            out->push_back(x);
            state = now;
        }
        i = j;
    }
}

bool Csg::intersect(const Ray& ray, uint32_t, Real tmin, Real tmax, ShapeHit* hit) const {
    std::vector<Crossing> xs;
    bool start;
    crossings(ray, &xs, &start);
    for (const Crossing& x : xs)
        if (x.t > tmin && x.t < tmax) {
            hit->t = x.t;
            hit->u = hit->v = 0;
            return true;
        }
    return false;
}

void Csg::fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const {
    std::vector<Crossing> xs;
    bool start;
    crossings(ray, &xs, &start);
    const Crossing* best = nullptr;
    for (const Crossing& x : xs)
        if (!best || std::abs(x.t - hit.t) < std::abs(best->t - hit.t)) best = &x;
    const Child& c = children_[best->hit.shape];
    if (c.csg) {
        ShapeHit inner = best->hit;
        inner.shape = c.shape->id;
        c.shape->fill(ray, inner, isect);
    } else {
        c.shape->fill(ray, best->hit, isect);
    }
    if (best->flip) {
        isect->normal = -isect->normal;
        isect->geometric_normal = -isect->geometric_normal;
    }
    if (!isect->material) isect->material = material;
    isect->interior = interior;  // the solid's medium, not its children's
    isect->t = hit.t;
    isect->shape = id;
    isect->prim = 0;
    isect->object_key = id;
}

}  // namespace snell
