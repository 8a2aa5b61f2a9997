#include "snell/camera/camera.h"

#include <cmath>

namespace snell {

CameraDesc camera_at(const CameraDesc& desc, double t) {
    CameraDesc d = desc;
    const auto& path = desc.path;
    if (path.empty()) return d;
    auto place = [&](const CameraDesc::Key& k) {
        d.position = k.position;
        d.look_at = k.look_at;
        d.up = k.up;
        d.fov = k.fov;
    };
    if (!(t > path.front().time)) {
        place(path.front());
    } else if (!(t < path.back().time)) {
        place(path.back());
    } else {
        size_t i = 1;
        while (path[i].time <= t) ++i;  // path[i - 1].time <= t < path[i].time
        const CameraDesc::Key &a = path[i - 1], &b = path[i];
        double f = (t - a.time) / (b.time - a.time);
        d.position = a.position + (b.position - a.position) * f;
        d.look_at = a.look_at + (b.look_at - a.look_at) * f;
        d.up = a.up + (b.up - a.up) * f;
        d.fov = a.fov + (b.fov - a.fov) * f;
    }
    return d;
}

std::string camera_problem(const CameraDesc& c) {
    Vector3 n = c.look_at - c.position;
    if (!(length(n) > 0)) return "look_at equals position, so there is no view direction";
    if (!(length(c.up) > 0)) return "up is the zero vector";
    if (length(cross(normalize(n), normalize(c.up))) < 1e-9)
        return "up is parallel to the view direction (look_at - position), so the image "
               "has no orientation";
    if (!(c.fov > 0 && c.fov < 180))
        return "the field of view is not in (0, 180) degrees";
    return "";
}

Camera::Camera(const CameraDesc& desc, int width, int height) : desc_(desc) {
    n_ = normalize(desc.look_at - desc.position);
    u_ = normalize(cross(n_, desc.up));
    v_ = cross(u_, n_);
    // View window at focal distance d = 1: w_v = d tan(theta), h_v = w_v / a (15.15),
    // theta half the full horizontal field of view.
    double a = double(width) / height;
    double wv = std::tan(radians(desc.fov / 2)), hv = wv / a;
    if (desc.orthographic) wv = desc.view_width / 2, hv = wv / a;
    p_ul_ = desc.position + n_ - u_ * wv + v_ * hv;  // (15.16), (15.17)
    if (desc.orthographic) p_ul_ = desc.position - u_ * wv + v_ * hv;
    du_ = u_ * (2 * wv / width);  // (15.18), (15.19)
    dv_ = v_ * (2 * hv / height);
    focus_ = desc.focus_distance > 0 ? desc.focus_distance
                                     : distance(desc.look_at, desc.position);
}

Ray Camera::generate(double x, double y, double lu, double lv) const {
    Point3 p = p_ul_ + du_ * x - dv_ * y;  // (15.20) at x = i + 1/2, y = j + 1/2
    if (desc_.orthographic) {
        Ray ray;
        ray.direction = n_;
        ray.origin = p + n_ * desc_.near;
        return ray;
    }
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
