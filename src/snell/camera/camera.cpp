#include "snell/camera/camera.h"

#include <cmath>

namespace snell {

Camera::Camera(const CameraDesc& desc, int width, int height) : desc_(desc) {
    n_ = normalize(desc.look_at - desc.position);
    u_ = normalize(cross(n_, desc.up));
    v_ = cross(u_, n_);
    // View window at focal distance d = 1: w_v = d tan(theta), h_v = w_v / a (15.15),
    // theta half the full horizontal field of view.
    double a = double(width) / height;
    double wv = std::tan(radians(desc.fov / 2)), hv = wv / a;
    p_ul_ = desc.position + n_ - u_ * wv + v_ * hv;  // (15.16), (15.17)
    du_ = u_ * (2 * wv / width);                     // (15.18), (15.19)
    dv_ = v_ * (2 * hv / height);
    focus_ = desc.focus_distance > 0 ? desc.focus_distance
                                     : distance(desc.look_at, desc.position);
}

Ray Camera::generate(double x, double y, double lu, double lv) const {
    Point3 p = p_ul_ + du_ * x - dv_ * y;       // (15.20) at x = i + 1/2, y = j + 1/2
    Vector3 r = normalize(p - desc_.position);  // (15.21)
    Point3 c = desc_.position;
    if (desc_.aperture > 0) {
        // Thin lens: the point at focus distance along the pinhole ray stays sharp.
        Point3 focus = c + r * (focus_ / dot(r, n_));
        double radius = desc_.aperture / 2 * std::sqrt(lu);
        double phi = 2 * kPi * lv;
        c = c + u_ * (radius * std::cos(phi)) + v_ * (radius * std::sin(phi));
        r = normalize(focus - c);
    }
    Ray ray;
    ray.direction = r;
    if (desc_.near_shape == NearShape::kSphere) {
        ray.origin = c + r * desc_.near;  // (15.23)
    } else {
        ray.origin = c + r * (desc_.near / dot(r, n_));  // on the plane at `near` along n
    }
    return ray;
}

}  // namespace snell
