#include "snell/camera/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace snell {
namespace {

CameraDesc looking(const Point3& from, const Point3& to, double fov) {
    CameraDesc d;
    d.position = from;
    d.look_at = to;
    d.fov = fov;
    return d;
}

TEST(Camera, RayDirectionsFollowEquations15_16To15_21) {
    CameraDesc desc = looking({1, 2, 3}, {-2, 0.5, -4}, 70);
    const int w = 40, h = 30;
    Camera cam(desc, w, h);
    Vector3 n = normalize(desc.look_at - desc.position);
    Vector3 u = normalize(cross(n, desc.up)), v = cross(u, n);
    double theta = radians(desc.fov / 2), a = double(w) / h;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            Ray r = cam.generate(i + 0.5, j + 0.5);
            // Independent form: centre of pixel (i, j) in normalized device coordinates.
            double sx = (2 * (i + 0.5) / w - 1) * std::tan(theta);
            double sy = (1 - 2 * (j + 0.5) / h) * std::tan(theta) / a;
            Vector3 e = normalize(n + u * sx + v * sy);
            EXPECT_NEAR(r.direction.x, e.x, 1e-12);
            EXPECT_NEAR(r.direction.y, e.y, 1e-12);
            EXPECT_NEAR(r.direction.z, e.z, 1e-12);
            EXPECT_EQ(r.origin, desc.position);
        }
}

TEST(Camera, FovIsTheFullHorizontalAngleAndPixelsAreSquare) {
    Camera cam(looking({0, 0, 0}, {0, 0, -1}, 90), 200, 100);
    Ray left = cam.generate(0, 50), right = cam.generate(200, 50);
    EXPECT_NEAR(std::acos(dot(left.direction, right.direction)), radians(90), 1e-12);
    // Square pixels: the pixel steps have equal length (15.19).
    EXPECT_NEAR(length(cam.du()), length(cam.dv()), 1e-15);
    // Upper-left origin: pixel (0, 0) is up and to the left.
    Ray ul = cam.generate(0.5, 0.5);
    EXPECT_LT(ul.direction.x, 0);
    EXPECT_GT(ul.direction.y, 0);
}

TEST(Camera, NearClippingStartsRaysOnASphereOrAPlane) {
    CameraDesc d = looking({0, 0, 0}, {0, 0, -1}, 90);
    d.near = 2;
    d.near_shape = NearShape::kSphere;
    Camera sphere(d, 64, 64);
    d.near_shape = NearShape::kPlane;
    Camera plane(d, 64, 64);
    for (double x : {0.5, 10.5, 63.5}) {
        Ray a = sphere.generate(x, 5.5), b = plane.generate(x, 5.5);
        EXPECT_NEAR(length(a.origin - d.position), 2, 1e-12);  // (15.23)
        EXPECT_NEAR(-b.origin.z, 2, 1e-12);                    // on the plane z = -2
        EXPECT_NEAR(a.direction.x, b.direction.x, 1e-15);
    }
}

TEST(Camera, OrthographicRaysAreParallelFromAWindowViewWidthWide) {
    CameraDesc d = looking({1, 2, 3}, {1, 2, -7}, 60);
    d.orthographic = true;
    d.view_width = 4;
    d.near = 0.5;
    Camera cam(d, 40, 20);
    // The window is 4 wide and 2 high (square pixels), centred on the position, in the
    // plane through it; every ray runs along the view direction.
    Ray left = cam.generate(0, 10), right = cam.generate(40, 10),
        top = cam.generate(20, 0);
    for (const Ray& r : {left, right, top}) {
        EXPECT_NEAR(r.direction.x, 0, 1e-15);
        EXPECT_NEAR(r.direction.z, -1, 1e-15);
        EXPECT_NEAR(r.origin.z, 3 - 0.5, 1e-12);  // started at `near` along n
    }
    EXPECT_NEAR(left.origin.x, 1 - 2, 1e-12);
    EXPECT_NEAR(right.origin.x, 1 + 2, 1e-12);
    EXPECT_NEAR(top.origin.y, 2 + 1, 1e-12);
}

TEST(Camera, ThinLensRaysMeetAtTheFocusDistance) {
    CameraDesc d = looking({0, 0, 0}, {0, 0, -5}, 40);
    d.aperture = 0.5;
    Camera cam(d, 32, 32);
    Ray a = cam.generate(10.5, 20.5, 0.1, 0.2), b = cam.generate(10.5, 20.5, 0.9, 0.7);
    // Both reach z = -5 at the same point.
    Point3 pa = a.at((-5 - a.origin.z) / a.direction.z),
           pb = b.at((-5 - b.origin.z) / b.direction.z);
    EXPECT_NEAR(distance(pa, pb), 0, 1e-12);
    EXPECT_GT(distance(a.origin, b.origin), 0.01);
}

}  // namespace
}  // namespace snell
