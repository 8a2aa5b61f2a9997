#include "snell/camera/camera.h"

#include <algorithm>
#include <cmath>

#include "snell/camera/lens_system.h"
#include "snell/sampling/warp.h"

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
    width_ = full_width_ = width;
    height_ = full_height_ = height;
    if (desc.lens) {
        // The film's diagonal split by the image's aspect (pbrt-v4's physical extent).
        double aspect = double(height) / width, diag = desc.lens->film_diagonal();
        film_x_ = std::sqrt(diag * diag / (1 + aspect * aspect));
        film_y_ = aspect * film_x_;
    }
    window_area_ = (2 * wv) * (2 * hv);
    if (desc.aperture > 0) lens_area_ = kPi * sqr(desc.aperture / 2);
}

Camera::Camera(const CameraDesc& desc, int width, int height, int crop_x, int crop_y,
               int crop_width, int crop_height)
    : Camera(desc, width, height) {
    crop_x_ = crop_x;
    crop_y_ = crop_y;
    width_ = crop_width;
    height_ = crop_height;
}

std::string Camera::importance_problem() const {
    if (desc_.orthographic) return "an orthographic camera";
    if (desc_.lens) return "a realistic camera (a lens system)";
    if (desc_.spherical != SphericalMapping::kNone) return "a spherical camera";
    return "";
}

double Camera::We(const Point3& origin, const Vector3& w, double* x, double* y) const {
    double c = dot(w, n_);
    if (!(c > 0)) return 0;
    // The pinhole ray through the point of the focal plane this ray reaches.
    Vector3 r = w;
    if (desc_.aperture > 0) r = (origin + w * (focus_ / c)) - desc_.position;
    double rc = dot(r, n_);
    if (!(rc > 0)) return 0;
    Point3 q = desc_.position + r / rc;  // on the view window at distance 1
    double px = dot(q - p_ul_, u_) / length(du_) - crop_x_,
           py = dot(p_ul_ - q, v_) / length(dv_) - crop_y_;
    if (!(px >= 0 && px < width_ && py >= 0 && py < height_)) return 0;
    *x = px;
    *y = py;
    return 1 / (window_area_ * lens_area_ * sqr(sqr(c)));
}

void Camera::pdf_we(const Point3& origin, const Vector3& w, double* pdf_pos,
                    double* pdf_dir) const {
    double x, y;
    *pdf_pos = *pdf_dir = 0;
    if (We(origin, w, &x, &y) == 0) return;
    double c = dot(w, n_);
    *pdf_pos = 1 / lens_area_;
    *pdf_dir = 1 / (window_area_ * c * c * c);
}

Point3 Camera::lens_point(const Ray& ray) const {
    if (desc_.near <= 0 || desc_.orthographic || desc_.lens) return ray.origin;
    if (desc_.spherical != SphericalMapping::kNone)
        return ray.origin - ray.direction * desc_.near;
    double t = desc_.near_shape == NearShape::kSphere
                   ? desc_.near
                   : desc_.near / dot(ray.direction, n_);
    return ray.origin - ray.direction * t;
}

std::optional<CameraWiSample> Camera::sample_wi(const Point3& ref, Point2 u) const {
    CameraWiSample s;
    s.p_lens = desc_.position;
    if (desc_.aperture > 0) {
        double radius = desc_.aperture / 2 * std::sqrt(u.x), phi = 2 * kPi * u.y;
        s.p_lens =
            s.p_lens + u_ * (radius * std::cos(phi)) + v_ * (radius * std::sin(phi));
    }
    Vector3 d = s.p_lens - ref;
    double dist = length(d);
    if (!(dist > 0)) return std::nullopt;
    s.wi = d / dist;
    // Near clipping: the camera's rays start `near` from the lens (on a sphere or a
    // plane), so nothing nearer is seen.
    if (desc_.near > 0) {
        double along = desc_.near_shape == NearShape::kSphere ? dist : -dot(d, n_);
        if (along < desc_.near) return std::nullopt;
    }
    s.We = We(s.p_lens, -s.wi, &s.x, &s.y);
    double c = absdot(n_, s.wi);
    if (s.We == 0 || !(c > 0)) return std::nullopt;
    s.pdf = dist * dist / (c * lens_area_);
    return s;
}

Ray Camera::generate(double x, double y, double lu, double lv, double* weight) const {
    if (weight) *weight = 1;
    if (desc_.lens) {
        // The film point the image position looks from (the lens turns the image over:
        // the upper left of the image is the lower right of the film), traced out
        // through the lens and carried from the lens's space (x right, y up, z along
        // the view) into the world.
        double fx = (0.5 - x / full_width_) * film_x_,
               fy = (y / full_height_ - 0.5) * film_y_;
        Ray l;
        double w = desc_.lens->sample(fx, fy, {lu, lv}, &l);
        if (weight) *weight = w;
        Ray ray;
        if (w == 0) {
            ray.origin = desc_.position;
            ray.direction = n_;
            return ray;
        }
        ray.origin = desc_.position + u_ * l.origin.x + v_ * l.origin.y + n_ * l.origin.z;
        ray.direction =
            normalize(u_ * l.direction.x + v_ * l.direction.y + n_ * l.direction.z);
        return ray;
    }
    if (desc_.spherical != SphericalMapping::kNone) {
        // The map's direction for (u, v), in the map's frame (+x right, +y up, -z along
        // the view), then in the camera's.
        const double u = x / full_width_, v = y / full_height_;
        Vector3 m;
        if (desc_.spherical == SphericalMapping::kEquirect) {
            double theta = kPi * v, phi = 2 * kPi * (u - 0.5);  // phi 0 along the view
            m = {std::sin(theta) * std::sin(phi), std::cos(theta),
                 -std::sin(theta) * std::cos(phi)};
        } else {
            // Past an edge of the square (a filter wider than a pixel), across the
            // seam to where the sphere continues (pbrt-v4's WrapEqualAreaSquare).
            double a = u, b = v;
            if (a < 0) {
                a = -a, b = 1 - b;
            } else if (a > 1) {
                a = 2 - a, b = 1 - b;
            }
            if (b < 0) {
                a = 1 - a, b = -b;
            } else if (b > 1) {
                a = 1 - a, b = 2 - b;
            }
            m = equal_area_square_to_sphere(
                {std::clamp(a, 0.0, 1.0), std::clamp(b, 0.0, 1.0)});
        }
        Ray ray;
        ray.direction = normalize(u_ * m.x + v_ * m.y - n_ * m.z);
        ray.origin = desc_.position + ray.direction * desc_.near;
        return ray;
    }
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
