// An orthonormal frame (x, y, z): the shading frame of a surface point, with z its
// shading normal. BSDFs work in it, where cos(theta) is simply the z coordinate.
#pragma once

#include "snell/math/vector.h"

namespace snell {

struct Frame {
    Vector3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};

    Frame() = default;
    Frame(const Vector3& x_, const Vector3& y_, const Vector3& z_)
        : x(x_), y(y_), z(z_) {}
    // Any frame around the unit vector z.
    static Frame from_z(const Vector3& z) {
        Frame f;
        f.z = z;
        coordinate_system(z, &f.x, &f.y);
        return f;
    }
    // The frame around unit z whose x axis is the direction of `tangent` made
    // perpendicular to z; any frame when the tangent is (nearly) parallel to z.
    static Frame from_z_tangent(const Vector3& z, const Vector3& tangent) {
        Vector3 t = tangent - z * dot(tangent, z);
        Real l2 = length_squared(t);
        if (!(l2 > 1e-20 * length_squared(tangent)) || !(l2 > 0)) return from_z(z);
        Frame f;
        f.z = z;
        f.x = t / std::sqrt(l2);
        f.y = cross(z, f.x);
        return f;
    }
    Vector3 to_local(const Vector3& v) const { return {dot(v, x), dot(v, y), dot(v, z)}; }
    Vector3 from_local(const Vector3& v) const { return x * v.x + y * v.y + z * v.z; }
};

}  // namespace snell
