// The chapter's pinhole camera (15.15-15.23), with an optional thin lens, or an
// orthographic projection.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "snell/math/ray.h"
#include "snell/math/vector.h"

namespace snell {

enum class NearShape { kSphere, kPlane };

class LensSystem;

// A panorama's layout (projection: spherical): none, an equirectangular image or
// pbrt-v4's octahedral equal-area square, each the layout of snell's environment maps.
enum class SphericalMapping { kNone, kEquirect, kEqualArea };

struct CameraDesc {
    Point3 position{0, 0, 0};
    Point3 look_at{0, 0, -1};
    Vector3 up{0, 1, 0};
    double fov = 60;  // full horizontal field of view, degrees
    double near = 0;
    NearShape near_shape = NearShape::kSphere;
    double aperture = 0;
    double focus_distance = 0;  // 0: distance to look_at
    // Orthographic: parallel rays along the view direction from a window `view_width`
    // wide (scene units) centred on the position, in the plane through it.
    bool orthographic = false;
    double view_width = 2;
    // A panorama around the position (projection: spherical): pixel (u, v) of the
    // image looks where texel (u, v) of an environment map of the same layout lies,
    // with the map's frame turned to the camera's (-z along the view, +y up).
    SphericalMapping spherical = SphericalMapping::kNone;
    // A real lens (projection: realistic): rays from the film at `position` traced
    // through its elements toward look_at; fov, near, aperture and focus_distance are
    // then the lens's own.
    std::shared_ptr<const LensSystem> lens;
    double shutter_open = 0, shutter_close = 0;  // the instants rays sample
    // A camera path: placements at increasing scene times, interpolated linearly
    // (position, look_at, up, fov) and held before the first and after the last.
    struct Key {
        double time = 0;
        Point3 position, look_at;
        Vector3 up;
        double fov = 60;
    };
    std::vector<Key> path;
};

// The camera's placement at scene time t (desc itself when it has no path).
CameraDesc camera_at(const CameraDesc& desc, double t);
// Why desc cannot make an image ("" when it can): look_at at the position, up parallel
// to the view direction, a field of view outside (0, 180).
std::string camera_problem(const CameraDesc& desc);

// A direction toward the camera sampled from a point in the scene (pbrt's
// Camera::SampleWi), for paths traced from the lights.
struct CameraWiSample {
    double We = 0;   // importance of the ray from p_lens toward the point
    Vector3 wi;      // unit, from the point toward p_lens
    double pdf = 0;  // solid angle at the point
    Point3 p_lens;   // the point on the lens (the centre of projection for a pinhole)
    double x = 0, y = 0;  // image position in pixels from the upper-left corner
};

class Camera {
  public:
    Camera() = default;
    // desc must be valid (see io/scene_loader): position != look_at, up not parallel
    // to the view direction, 0 < fov < 180.
    Camera(const CameraDesc& desc, int width, int height);
    // The camera of a `width` x `height` image of which only the `crop_width` x
    // `crop_height` pixels from (crop_x, crop_y) are rendered: generate() still takes
    // the full image's positions, while pixel() and We() speak of the crop's pixels (its
    // (0, 0) the full image's (crop_x, crop_y)); the projection and the importance's
    // normalization are the full image's.
    Camera(const CameraDesc& desc, int width, int height, int crop_x, int crop_y,
           int crop_width, int crop_height);

    // Ray through image position (x, y) in pixels from the upper-left corner: pixel
    // (i, j)'s centre is (i + 0.5, j + 0.5) (15.20). (lu, lv) in [0,1)^2 pick the lens
    // point when the aperture is open. The ray starts on the near clipping surface.
    // *weight (if given) receives the ray's weight: 1, but for a realistic camera its
    // exposure (0 where the lens blocks it).
    Ray generate(double x, double y, double lu = 0.5, double lv = 0.5,
                 double* weight = nullptr) const;
    // The ray through offset `in` from the upper-left corner of pixel p of the image
    // rendered (the crop's pixel p when cropped; `in` leaves [0,1)^2 under a filter
    // wider than a pixel), computed from the full image's position exactly as an
    // uncropped render computes it, so that a crop renders the same numbers.
    Ray pixel(Pixel p, Point2 in, double lu = 0.5, double lv = 0.5,
              double* weight = nullptr) const {
        return generate(double(p.x + crop_x_) + in.x, double(p.y + crop_y_) + in.y, lu,
                        lv, weight);
    }
    // The crop's first pixel in the full image ((0, 0) without a crop).
    int crop_x() const { return crop_x_; }
    int crop_y() const { return crop_y_; }
    bool has_lens() const { return desc_.aperture > 0 || desc_.lens; }
    bool has_shutter() const { return desc_.shutter_close > desc_.shutter_open; }
    // The instant for u in [0, 1): uniform over the shutter interval.
    double time(double u) const {
        return desc_.shutter_open + u * (desc_.shutter_close - desc_.shutter_open);
    }

    // --- importance (pbrt-v3's PerspectiveCamera::We, Pdf_We, Sample_Wi) ---
    // The camera's rays as a measurement: a ray leaving the lens at origin along unit w
    // carries importance We = 1 / (A_window * A_lens * cos^4 theta) when it passes
    // through the image (A_window the view window's area at distance 1), else 0; *x, *y
    // receive its image position. Only the pinhole and thin-lens perspective camera has
    // it (not the orthographic camera: see importance_problem); sample_wi honours near
    // clipping.
    double We(const Point3& origin, const Vector3& w, double* x, double* y) const;
    // The densities of generate() for that ray: of its origin over the lens area, of
    // its direction in solid angle.
    void pdf_we(const Point3& origin, const Vector3& w, double* pdf_pos,
                double* pdf_dir) const;
    // The point on the lens a ray generate() made left from (before near clipping moved
    // its origin).
    Point3 lens_point(const Ray& ray) const;
    // A point on the lens seen from `ref`, with u choosing it on a thin lens.
    std::optional<CameraWiSample> sample_wi(const Point3& ref, Point2 u) const;
    // Why rays cannot be traced toward this camera ("" when they can).
    std::string importance_problem() const;
    const Point3& position() const { return desc_.position; }

    const Vector3& n() const { return n_; }
    const Vector3& u() const { return u_; }
    const Vector3& v() const { return v_; }
    const Point3& upper_left() const { return p_ul_; }
    const Vector3& du() const { return du_; }
    const Vector3& dv() const { return dv_; }

  private:
    CameraDesc desc_;
    Vector3 n_, u_, v_;  // view direction, right, up (15.15)
    Point3 p_ul_;        // upper-left corner of the view window (15.16, 15.17)
    Vector3 du_, dv_;    // pixel steps (15.18, 15.19)
    double focus_ = 1;
    int width_ = 1, height_ = 1;  // the image rendered (the crop's size)
    int full_width_ = 1, full_height_ = 1;
    double film_x_ = 0, film_y_ = 0;  // a realistic camera's film size (scene units)
    int crop_x_ = 0, crop_y_ = 0;
    double window_area_ = 1, lens_area_ = 1;  // at distance 1; 1 for a pinhole
};

}  // namespace snell
