#include "snell/camera/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "snell/image/image_io.h"
#include "test_util.h"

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

namespace snell {
namespace {

// A spherical camera at the environment map's centre, facing its -z with +y up, sees
// the map itself: each pixel's centre looks at the same texel's centre, in both
// layouts.
TEST(SphericalCamera, SeesItsEnvironmentMapTexelForTexel) {
    for (std::string mapping : {"equirect", "equal_area"}) {
        SCOPED_TRACE(mapping);
        const int w = 16, h = mapping == "equirect" ? 8 : 16;
        Image map(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                map.at(x, y) =
                    Color(0.1 + x / 20.0, 0.2 + y / 20.0, (x * 7 + y * 3) % 5 / 5.0);
        std::string file = test::temp_dir() + "/sky-" + mapping + ".exr";
        write_image(map, file);
        auto scene =
            test::scene_from("version: 1\nimage: {width: " + std::to_string(w) +
                             ", height: " + std::to_string(h) +
                             "}\ncamera: {position: [0, 0, 0], look_at: [0, 0, -1], "
                             "projection: spherical, "
                             "mapping: " +
                             mapping + "}\nrender: {integrator: whitted, samples: 1}\n" +
                             "lights: [{type: environment, file: " + file +
                             ", mapping: " + mapping + "}]\nobjects: []\n");
        Image img = test::render_scene(*scene);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(img.at(x, y)[c], map.at(x, y)[c], 1e-4)
                        << x << " " << y << " channel " << c;
    }
    // Past the equal-area square's edge (a wide filter's samples), the view continues
    // across the seam as the sphere does: (-u, v) is (u, 1 - v), (u, -v) is (1 - u, v).
    CameraDesc d;
    d.spherical = SphericalMapping::kEqualArea;
    Camera cam(d, 40, 40);
    for (auto [a, b] : {std::pair{Point2{-0.1, 0.3}, Point2{0.1, 0.7}},
                        {Point2{1.05, 0.2}, Point2{0.95, 0.8}},
                        {Point2{0.3, -0.05}, Point2{0.7, 0.05}},
                        {Point2{0.6, 1.1}, Point2{0.4, 0.9}}}) {
        Vector3 x = cam.generate(a.x * 40, a.y * 40).direction,
                y = cam.generate(b.x * 40, b.y * 40).direction;
        EXPECT_NEAR(length(x - y), 0, 1e-12) << a.x << " " << a.y;
    }
    std::string e = test::load_error(
        "version: 1\ncamera: {position: [0, 0, 0], look_at: [0, 0, -1], projection: "
        "spherical, aperture: 0.1}\nobjects: []\n");
    EXPECT_NE(e.find("a spherical camera has no lens"), std::string::npos) << e;
}

}  // namespace
}  // namespace snell
