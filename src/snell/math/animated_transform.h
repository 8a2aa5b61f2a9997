// A transform that changes over time (motion blur): keyframes, each decomposed into a
// translation, a rotation (a unit quaternion) and a stretch (a symmetric matrix, by polar
// decomposition, as Shoemake and Duff 1992 and pbrt's AnimatedTransform do), and
// interpolated piecewise: translation and stretch linearly, rotation by slerp, so a
// rotating object turns about its axis instead of shrinking through the chord.
#pragma once

#include <array>
#include <vector>

#include "snell/math/bounds.h"
#include "snell/math/transform.h"

namespace snell {

struct Quaternion {
    Real w = 1, x = 0, y = 0, z = 0;
};

class AnimatedTransform {
  public:
    struct Keyframe {
        Real time;
        Transform transform;
    };
    // At least one keyframe, times strictly increasing.
    explicit AnimatedTransform(std::vector<Keyframe> keys);
    // The transform at time t (the first or last keyframe outside their span).
    Transform at(Real t) const;
    bool moving() const { return keys_.size() > 1; }
    Real start_time() const { return keys_.front().time; }
    Real end_time() const { return keys_.back().time; }
    // A box holding b's image at every instant of the keyframes' span.
    Bounds3 motion_bounds(const Bounds3& b) const;

    // The decomposition of one affine map: M = T R S.
    struct Parts {
        Vector3 t;
        Quaternion r;
        std::array<std::array<Real, 3>, 3> s;
    };
    static Parts decompose(const Matrix4& m);
    static Matrix4 compose(const Parts& p);

  private:
    std::vector<Keyframe> keys_;
    std::vector<Parts> parts_;
};

}  // namespace snell
