#include "snell/scene/instance.h"

#include <tbb/enumerable_thread_specific.h>

#include <cmath>

#include "snell/math/random.h"

namespace snell {
namespace {

tbb::enumerable_thread_specific<BoundsStats>& stats() {
    static tbb::enumerable_thread_specific<BoundsStats> s;
    return s;
}

constexpr size_t kMaxHull = 256;

// Kay and Kajiya's seven slab normals: the axes and the four cube diagonals.
const Vector3 kSlabNormals[7] = {{1, 0, 0},  {0, 1, 0},  {0, 0, 1}, {1, 1, 1},
                                 {1, 1, -1}, {1, -1, 1}, {-1, 1, 1}};

}  // namespace

const char* bounds_kind_name(BoundsKind k) {
    static const char* names[] = {"none", "sphere", "aabb", "obb", "slabs"};
    return names[static_cast<int>(k)];
}

BoundsStats bounds_stats_total() {
    BoundsStats t;
    for (const BoundsStats& s : stats())
        for (int k = 0; k < kBoundsKinds; ++k) {
            t.tests[k] += s.tests[k];
            t.rejections[k] += s.rejections[k];
        }
    return t;
}

void bounds_stats_reset() { stats().clear(); }

Prototype::Prototype(std::vector<std::unique_ptr<Shape>> shapes)
    : shapes_(std::move(shapes)) {
    for (size_t i = 0; i < shapes_.size(); ++i) {
        Shape* s = shapes_[i].get();
        s->id = static_cast<uint32_t>(i);
        ptrs_.push_back(s);
        triangles_ += s->triangle_count();
        levels_ = std::max(levels_, 1 + s->instance_levels());
        for (uint32_t p = 0; p < s->primitive_count(); ++p) {
            Bounds3 b = s->bounds(p);
            if (!b.is_finite()) {
                bounded_ = false;
                continue;
            }
            bounds_.extend(b);
            if (hull_.size() <= kMaxHull)
                for (int c = 0; c < 8; ++c)
                    hull_.emplace_back(b[c & 1].x, b[(c >> 1) & 1].y, b[(c >> 2) & 1].z);
        }
    }
    // Many primitives: the corners of the whole box stand for them (looser, still
    // conservative), so that placing an instance costs the same for any prototype.
    if (hull_.size() > kMaxHull) {
        hull_.clear();
        for (int c = 0; c < 8; ++c)
            hull_.emplace_back(bounds_[c & 1].x, bounds_[(c >> 1) & 1].y,
                               bounds_[(c >> 2) & 1].z);
    }
}

bool Prototype::build(const std::string& accel) {
    aggregate_ = make_aggregate(accel, ptrs_);
    return aggregate_ != nullptr;
}

Instance::Instance(std::shared_ptr<const Prototype> proto,
                   const Transform& world_from_local, BoundsKind kind)
    : proto_(std::move(proto)),
      world_from_local_(world_from_local),
      local_from_world_(world_from_local.inverse()),
      kind_(kind) {
    if (!proto_->bounded()) {
        // An infinite plane inside: no volume can bound it.
        kind_ = BoundsKind::kNone;
        world_bounds_ = Bounds3({-kInfinity, -kInfinity, -kInfinity},
                                {kInfinity, kInfinity, kInfinity});
        return;
    }
    // World-space bounds from the transformed corners: tighter than the transformed box.
    std::vector<Point3> pts;
    pts.reserve(proto_->hull().size());
    for (const Point3& p : proto_->hull()) {
        pts.push_back(world_from_local_(p));
        world_bounds_.extend(pts.back());
    }
    // Bounding sphere: centre of the box, radius to the farthest corner.
    sphere_center_ = world_bounds_.centroid();
    for (const Point3& p : pts)
        sphere_radius_ = std::max(sphere_radius_, distance(p, sphere_center_));
    for (int k = 0; k < 7; ++k) {
        slab_lo_[k] = kInfinity;
        slab_hi_[k] = -kInfinity;
        for (const Point3& p : pts) {
            Real d = dot(Vector3(p.x, p.y, p.z), kSlabNormals[k]);
            slab_lo_[k] = std::min(slab_lo_[k], d);
            slab_hi_[k] = std::max(slab_hi_[k], d);
        }
    }
}

bool Instance::enter(const Ray& world, const Ray& local, Real tmin, Real tmax) const {
    int k = static_cast<int>(kind_);
    if (kind_ == BoundsKind::kNone) return true;
    BoundsStats& s = stats().local();
    ++s.tests[k];
    bool in = true;
    auto slab = [](const Bounds3& b, const Ray& r, Real t0, Real t1) {
        Vector3 inv(1 / r.direction.x, 1 / r.direction.y, 1 / r.direction.z);
        int neg[3] = {inv.x < 0, inv.y < 0, inv.z < 0};
        Real te;
        return intersect_bounds(b, r.origin, inv, neg, t0, t1, &te);
    };
    switch (kind_) {
        case BoundsKind::kAabb:
            in = slab(world_bounds_, world, tmin, tmax);
            break;
        case BoundsKind::kObb:  // the box in the instance's own frame (slide 58)
            in = slab(proto_->bounds(), local, tmin, tmax);
            break;
        case BoundsKind::kSphere: {
            Vector3 f = world.origin - sphere_center_;
            Real a = dot(world.direction, world.direction), b = dot(f, world.direction);
            Vector3 l = f - world.direction * (b / a);
            Real disc = sphere_radius_ * sphere_radius_ - dot(l, l);
            if (disc < 0) {
                in = false;
            } else {
                Real h = std::sqrt(disc * a) * (1 + 1e-9);
                in = (-b + h) / a >= tmin && (-b - h) / a <= tmax;
            }
            break;
        }
        case BoundsKind::kSlabs: {
            Real t0 = tmin, t1 = tmax;
            Vector3 o(world.origin.x, world.origin.y, world.origin.z);
            for (int i = 0; i < 7 && t0 <= t1; ++i) {
                Real dn = dot(world.direction, kSlabNormals[i]),
                     on = dot(o, kSlabNormals[i]);
                Real pad =
                    1e-9 * (std::abs(on) + std::abs(slab_hi_[i]) + std::abs(slab_lo_[i]));
                if (dn == 0) {
                    if (on < slab_lo_[i] - pad || on > slab_hi_[i] + pad) t1 = -kInfinity;
                    continue;
                }
                Real ta = (slab_lo_[i] - pad - on) / dn,
                     tb = (slab_hi_[i] + pad - on) / dn;
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
            }
            in = t0 <= t1;
            break;
        }
        default:
            break;
    }
    if (!in) ++s.rejections[k];
    return in;
}

bool Instance::intersect(const Ray& ray, uint32_t, Real tmin, Real tmax,
                         ShapeHit* hit) const {
    Ray local = local_from_world_(ray);  // direction not renormalized: t is shared
    local.origin_shape = local.skip_shape = kNoShape;
    if (!enter(ray, local, tmin, tmax)) return false;
    ShapeHit h;
    if (!proto_->aggregate().intersect(local, tmin, tmax, &h)) return false;
    hit->push(h);
    return true;
}

void Instance::fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const {
    // The hit carries its path into the prototype: fill the inner surface directly.
    Ray local = local_from_world_(ray);
    local.origin_shape = local.skip_shape = kNoShape;
    ShapeHit h = hit.below();
    const Shape& inner = *proto_->shapes()[h.shape];
    inner.fill(local, h, isect);
    isect->t = hit.t;
    isect->point = world_from_local_(isect->point);
    isect->normal = normalize(world_from_local_(isect->normal));
    isect->geometric_normal = normalize(world_from_local_(isect->geometric_normal));
    isect->dpdu = world_from_local_(isect->dpdu);
    isect->dpdv = world_from_local_(isect->dpdv);
    isect->terminator_offset = world_from_local_(isect->terminator_offset);
    isect->object_key = mix64(isect->object_key * 0x9E3779B97F4A7C15ull + id + 1);
    isect->shape = id;
    isect->prim = 0;
    Bounds3 b = world_bounds_;
    isect->error = kOffsetScale * (max_abs_component(isect->point) +
                                   (b.is_finite() ? length(b.diagonal()) : 0));
}

MovingInstance::MovingInstance(std::shared_ptr<const Prototype> proto,
                               const Transform& parent, AnimatedTransform motion)
    : proto_(std::move(proto)), parent_(parent), motion_(std::move(motion)) {
    if (!proto_->bounded()) {
        world_bounds_ = Bounds3({-kInfinity, -kInfinity, -kInfinity},
                                {kInfinity, kInfinity, kInfinity});
        return;
    }
    world_bounds_ = parent_(motion_.motion_bounds(proto_->bounds()));
}

bool MovingInstance::intersect(const Ray& ray, uint32_t, Real tmin, Real tmax,
                               ShapeHit* hit) const {
    Ray local = world_from_local(ray.time).inverse()(ray);
    local.origin_shape = local.skip_shape = kNoShape;
    ShapeHit h;
    if (!proto_->aggregate().intersect(local, tmin, tmax, &h)) return false;
    hit->push(h);
    return true;
}

void MovingInstance::fill(const Ray& ray, const ShapeHit& hit, IsectPoint* isect) const {
    Transform w = world_from_local(ray.time);
    Ray local = w.inverse()(ray);
    local.origin_shape = local.skip_shape = kNoShape;
    ShapeHit h = hit.below();
    proto_->shapes()[h.shape]->fill(local, h, isect);
    isect->t = hit.t;
    isect->point = w(isect->point);
    isect->normal = normalize(w(isect->normal));
    isect->geometric_normal = normalize(w(isect->geometric_normal));
    isect->dpdu = w(isect->dpdu);
    isect->dpdv = w(isect->dpdv);
    isect->terminator_offset = w(isect->terminator_offset);
    isect->object_key = mix64(isect->object_key * 0x9E3779B97F4A7C15ull + id + 1);
    isect->shape = id;
    isect->prim = 0;
    Bounds3 b = world_bounds_;
    isect->error = kOffsetScale * (max_abs_component(isect->point) +
                                   (b.is_finite() ? length(b.diagonal()) : 0));
}

}  // namespace snell
