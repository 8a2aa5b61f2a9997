// The realistic camera's lens system: its focal length against the lensmaker's
// equation and a published design, focusing, the exposure its rays carry against an
// independent integration over the hemisphere, and its place in the camera and the
// scene format.
#include "snell/camera/lens_system.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "snell/camera/camera.h"
#include "snell/math/random.h"
#include "snell/scene/input_error.h"
#include "test_util.h"

namespace snell {
namespace {

// A biconvex singlet of radii 50 and -50 mm, 5 mm thick, index 1.5, 20 mm across,
// behind a 12 mm stop 2 mm in front of it.
std::vector<double> singlet() {
    return {0,   2,  1,   12,  //
            50,  5,  1.5, 20,  //
            -50, 50, 1,   20};
}

std::vector<double> dgauss() {
    std::vector<double> rows;
    std::string why =
        read_lens_file(test::source_dir() + "/scenes/lenses/dgauss-50mm.dat", &rows);
    EXPECT_EQ(why, "");
    return rows;
}

TEST(LensSystem, ASingletsFocalLengthIsTheLensmakersEquation) {
    std::string why;
    LensSystem lens = LensSystem::make(singlet(), 12, 35, 1e6, &why);
    ASSERT_EQ(why, "");
    // 1/f = (n - 1) (1/R1 - 1/R2 + (n - 1) d / (n R1 R2)), in metres.
    const double n = 1.5, r1 = 0.05, r2 = -0.05, d = 0.005;
    double f = 1 / ((n - 1) * (1 / r1 - 1 / r2 + (n - 1) * d / (n * r1 * r2)));
    EXPECT_NEAR(lens.focal_length(), f, 1e-4 * f);
    // Focused at infinity (here a kilometre), the film sits near the rear focal point:
    // the back focal distance f (1 - (n - 1) d / (n R1)).
    double bfd = f * (1 - (n - 1) * d / (n * r1));
    EXPECT_NEAR(lens.rear_z(), bfd, 2e-3 * bfd);
}

TEST(LensSystem, TheDoubleGaussIsAFiftyMillimetreLens) {
    std::string why;
    LensSystem lens = LensSystem::make(dgauss(), 17.1, 35, 10, &why);
    ASSERT_EQ(why, "");
    EXPECT_NEAR(lens.focal_length(), 0.050, 0.0015);  // its design's 50 mm, within 3%
    EXPECT_EQ(lens.interfaces().size(), 11u);
    EXPECT_NEAR(lens.front_z() - lens.rear_z(), 0.03204, 1e-9);  // the rows' thickness
}

// Rays from a point on the axis at the focus distance meet again on the film; from a
// point at half that distance they spread over a much wider spot.
TEST(LensSystem, FocusesAtItsFocusDistance) {
    std::string why;
    const double focus = 2;
    LensSystem lens = LensSystem::make(singlet(), 4, 35, focus, &why);
    ASSERT_EQ(why, "");
    auto spot = [&](double distance) {
        double widest = 0;
        int through = 0;
        for (int i = -4; i <= 4; ++i)
            for (int j = -4; j <= 4; ++j) {
                Point3 front(0.0005 * i, 0.0005 * j, lens.front_z());
                Point3 from(0, 0, distance);
                Ray in(from, normalize(front - from)), out;
                if (!lens.trace_from_scene(in, &out)) continue;
                ++through;
                double t = -out.origin.z / out.direction.z;  // to the film, z = 0
                widest = std::max(widest, std::hypot(out.at(t).x, out.at(t).y));
            }
        EXPECT_GT(through, 40) << distance;
        return widest;
    };
    double sharp = spot(focus), blurred = spot(focus / 2);
    EXPECT_LT(sharp, 2e-5);  // 20 micrometres
    EXPECT_GT(blurred, 10 * sharp);
}

// The mean weight of the rays from a film point is the irradiance there under a sky of
// radiance 1: the integral of cos theta over the directions that pass the lens, here
// summed independently over a fine grid of directions toward the rear element.
TEST(LensSystem, ExposureIsTheIrradianceThroughTheLens) {
    for (std::string shape : {"round", "pentagon"}) {
        SCOPED_TRACE(shape);
        std::string why;
        LensSystem lens = LensSystem::make(dgauss(), 8, 35, 3, &why, nullptr,
                                           ApertureMask::builtin(shape));
        ASSERT_EQ(why, "");
        for (double x : {0.0, 0.006, 0.014}) {
            SCOPED_TRACE(x);
            Rng rng(17);
            const int n = 200000;
            double mean = 0;
            for (int i = 0; i < n; ++i) {
                Ray out;
                mean += lens.sample(x, 0.001, {rng.uniform(), rng.uniform()}, &out) / n;
            }
            // Directions over the cone toward the rear element, in (cos theta, phi).
            const int k = 600;
            double irradiance = 0, cos_min = 0.8;
            for (int a = 0; a < k; ++a)
                for (int b = 0; b < k; ++b) {
                    double c = cos_min + (1 - cos_min) * (a + 0.5) / k;
                    double phi = 2 * kPi * (b + 0.5) / k, s = std::sqrt(1 - c * c);
                    Ray r(Point3(x, 0.001, 0),
                          Vector3(s * std::cos(phi), s * std::sin(phi), c));
                    double stop;
                    if (lens.trace_from_film(r, nullptr, &stop))
                        irradiance +=
                            stop * c * (1 - cos_min) * 2 * kPi / (double(k) * k);
                }
            ASSERT_GT(irradiance, 0);
            EXPECT_NEAR(mean, irradiance, 0.02 * irradiance);
        }
    }
}

// pbrt-v4's stop shapes: scaled to pass the round stop's share of the square (pi / 4 on
// average), and drawn as pbrt-v4 draws them, flipped (the pentagon's vertex at -y).
TEST(LensSystem, ApertureShapesAreTheStopsOfPbrt) {
    for (std::string name : {"gaussian", "square", "pentagon", "star"}) {
        ApertureMask m = ApertureMask::builtin(name);
        ASSERT_FALSE(m.empty()) << name;
        double sum = 0;
        for (float v : m.values) sum += v;
        EXPECT_NEAR(sum / m.values.size(), kPi / 4, 1e-5) << name;
    }
    EXPECT_TRUE(ApertureMask::builtin("hexagon").empty());
    ApertureMask square = ApertureMask::builtin("square");
    EXPECT_NEAR(square.at(0, 0), kPi, 1e-5);  // a quarter of the square, 4 x pi / 4
    EXPECT_EQ(square.at(0.9, 0), 0);
    EXPECT_EQ(square.at(2, 0), 0);
    ApertureMask pentagon = ApertureMask::builtin("pentagon");
    EXPECT_GT(pentagon.at(0, -0.75), 0);  // near the vertex
    EXPECT_EQ(pentagon.at(0, 0.75), 0);   // past the flat side, at 0.8 cos 36 = 0.65
    // An image: its top row at +y.
    ApertureMask top = ApertureMask::from_image(2, 2, {1, 1, 0, 0});
    EXPECT_GT(top.at(0, 0.5), 0);
    EXPECT_EQ(top.at(0, -0.9), 0);
}

TEST(LensSystem, BadPrescriptionsAreRefused) {
    std::string why;
    LensSystem::make({1, 2, 3}, 1, 35, 1, &why);
    EXPECT_NE(why.find("rows of 4 numbers"), std::string::npos) << why;
    LensSystem::make({50, 5, 1.5, 200, -50, 50, 1, 20}, 1, 35, 1, &why);
    EXPECT_NE(why.find("lens row 1: its aperture is wider than its sphere"),
              std::string::npos)
        << why;
    LensSystem::make(singlet(), 12, 35, 0.05, &why);  // nearer than it can focus
    EXPECT_NE(why.find("cannot focus"), std::string::npos) << why;
    LensSystem::make({-50, 5, 1.5, 20, 50, 50, 1, 20}, 1, 35, 1, &why);  // diverging
    EXPECT_FALSE(why.empty());
    std::vector<double> long_lens;
    for (int i = 0; i < 65; ++i) long_lens.insert(long_lens.end(), {50, 1, 1.5, 10});
    LensSystem::make(long_lens, 1, 35, 1, &why);
    EXPECT_NE(why.find("a lens of 65 interfaces (snell reads 64 at most)"),
              std::string::npos)
        << why;
    bool clamped = false;
    LensSystem::make(singlet(), 30, 35, 2, &why, &clamped);
    EXPECT_EQ(why, "");
    EXPECT_TRUE(clamped);
    std::vector<double> rows;
    std::string path = test::temp_dir() + "/bad.dat";
    std::ofstream(path) << "# a lens\n1 2 3 4\n5 six 7 8\n";
    EXPECT_EQ(read_lens_file(path, &rows), "line 3: expected a number, found 'six'");
}

// The camera looks through the lens where a pinhole camera in the same place looks: the
// image's upper left sees the scene's upper left, its centre along the view.
TEST(RealisticCamera, LooksWhereThePinholeLooks) {
    std::string why;
    CameraDesc d;
    d.position = Point3(1, 2, 3);
    d.look_at = Point3(1, 2, -7);
    d.fov = 40;
    d.lens = std::make_shared<LensSystem>(LensSystem::make(dgauss(), 4, 35, 10, &why));
    ASSERT_EQ(why, "");
    Camera cam(d, 64, 48);
    EXPECT_TRUE(cam.has_lens());
    EXPECT_NE(cam.importance_problem(), "");
    int through = 0;
    for (auto [x, y] : {std::pair{32.0, 24.0}, {4.0, 4.0}, {60.0, 40.0}}) {
        for (double u : {0.3, 0.5, 0.7}) {
            double w;
            Ray r = cam.generate(x, y, u, 0.5, &w);
            if (w == 0) continue;
            ++through;
            EXPECT_NEAR(length(r.direction), 1, 1e-12);
            EXPECT_LT(r.direction.z, -0.7);  // toward look_at
            if (x == 32) {                   // the centre looks along the view
                EXPECT_NEAR(r.direction.x, 0, 0.01);
                EXPECT_NEAR(r.direction.y, 0, 0.01);
                continue;
            }
            // Left of centre looks left (-x), above looks up (+y), and the reverse.
            EXPECT_EQ(r.direction.x < 0, x < 32) << x;
            EXPECT_EQ(r.direction.y > 0, y < 24) << y;
        }
    }
    EXPECT_GE(through, 6);
}

// The scene format: a lens file or inline rows; its mistakes at the key.
TEST(RealisticCamera, LoadsFromYaml) {
    const std::string head = "version: 1\nimage: {width: 16, height: 12}\n";
    const std::string tail =
        "render: {integrator: path, samples: 4}\n"
        "lights: [{type: environment, color: 1}]\n"
        "objects: [{type: sphere, center: [0, 0, -10], radius: 1}]\n";
    auto scene = test::scene_from(
        head +
        "camera: {position: [0, 0, 0], look_at: [0, 0, -1], projection: realistic, "
        "lens: ../../scenes/lenses/dgauss-50mm.dat, aperture_diameter: 10, "
        "focus_distance: 10}\n" +
        tail);
    ASSERT_TRUE(scene->camera_desc.lens);
    EXPECT_NEAR(scene->camera_desc.lens->focal_length(), 0.05, 0.0015);
    // Under a uniform sky the image is the irradiance the lens lets through: dimmer
    // toward the corners (vignetting), never brighter than the open hemisphere's pi.
    Image img = test::render_scene(*scene);
    double centre = img.at(8, 6).g, corner = img.at(0, 0).g;
    EXPECT_GT(centre, 0);
    EXPECT_LT(centre, kPi);
    EXPECT_LT(corner, centre);
    auto error = [&](const std::string& camera) {
        return test::load_error(head +
                                "camera: {position: [0, 0, 0], look_at: [0, 0, -1], " +
                                camera + "}\n" + tail);
    };
    auto shaped = test::scene_from(
        head +
        "camera: {position: [0, 0, 0], look_at: [0, 0, -1], projection: realistic, "
        "lens: ../../scenes/lenses/dgauss-50mm.dat, aperture_diameter: 10, "
        "aperture_shape: star}\n" +
        tail);
    ASSERT_TRUE(shaped->camera_desc.lens);
    EXPECT_NE(error("projection: realistic, lens: ../../scenes/lenses/dgauss-50mm.dat, "
                    "aperture_shape: hexagon")
                  .find("expected gaussian, square, pentagon, star or an image file"),
              std::string::npos);
    // A realistic camera's keys on another camera are warned about.
    auto pinhole = test::scene_from(
        head + "camera: {position: [0, 0, 0], look_at: [0, 0, -1], film_diagonal: 24}\n" +
        tail);
    ASSERT_EQ(pinhole->warnings.size(), 1u);
    EXPECT_NE(pinhole->warnings[0].find("camera.film_diagonal is a realistic camera's"),
              std::string::npos)
        << pinhole->warnings[0];
    EXPECT_NE(error("projection: realistic").find("needs 'lens'"), std::string::npos)

        << error("projection: realistic");
    EXPECT_NE(error("projection: realistic, lens: [1, 2, 3]").find("rows of 4"),
              std::string::npos);
    EXPECT_NE(error("projection: realistic, lens: nope.dat").find("cannot read it"),
              std::string::npos);
    std::string e = error(
        "projection: realistic, lens: [0, 2, 1, 12, 50, 5, 1.5, 20, -50, 50, 1, 20], "
        "focus_distance: 0.05");
    EXPECT_NE(e.find("test.yaml:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("cannot focus"), std::string::npos) << e;
    EXPECT_NE(error("projection: realistic, lens: ../../scenes/lenses/dgauss-50mm.dat, "
                    "aperture: 1")
                  .find("not 'aperture'"),
              std::string::npos);
}

}  // namespace
}  // namespace snell
