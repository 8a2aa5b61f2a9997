// CSG: identities on seeded random rays (comparing the lists of surface points), a lens
// that focuses where the thick-lens formula says, a cavity with two interfaces, and
// errors for open children.
#include "snell/geometry/csg.h"

#include <gtest/gtest.h>

#include <sstream>

#include "snell/geometry/box.h"
#include "snell/geometry/cylinder.h"
#include "snell/geometry/sphere.h"
#include "snell/geometry/triangle_mesh.h"
#include "snell/math/random.h"
#include "snell/shading/fresnel.h"
#include "test_util.h"

namespace snell {
namespace {

// Random closed solids about the origin.
std::unique_ptr<Shape> solid(uint64_t seed) {
    Rng rng(seed);
    if (seed >= 100) {  // centred on the origin, so that any two overlap
        double angle = 360 * rng.uniform();
        Vector3 axis{rng.uniform(), 1, rng.uniform()};
        Vector3 s{0.6 + rng.uniform(), 0.6 + rng.uniform(), 0.6 + rng.uniform()};
        Transform xf = Transform::rotate(angle, axis) * Transform::scale(s.x, s.y, s.z);
        if (seed % 2) return std::make_unique<Sphere>(xf, Point3(), 1.0);
        return std::make_unique<Box>(xf, Point3(-1, -1, -1), Point3(1, 1, 1));
    }
    Transform xf =
        Transform::translate({0.4 * rng.uniform() - 0.2, 0.4 * rng.uniform() - 0.2,
                              0.4 * rng.uniform() - 0.2}) *
        test::random_affine(rng) * Transform::scale(0.8, 0.8, 0.8);
    switch (seed % 4) {
        case 0:
            return std::make_unique<Sphere>(xf, Point3(), 1.0);
        case 1:
            return std::make_unique<Box>(xf, Point3(-1, -1, -1), Point3(1, 1, 1));
        case 2:
            return std::make_unique<Cylinder>(xf, 0.7, 1.5, true);
        default:
            return std::make_unique<Cone>(xf, 0.9, 1.5, true);
    }
}

std::unique_ptr<Csg> node(CsgOp op, std::vector<std::unique_ptr<Shape>> kids) {
    return std::make_unique<Csg>(op, std::move(kids));
}
template <typename... T>
std::vector<std::unique_ptr<Shape>> list(T... seeds) {
    std::vector<std::unique_ptr<Shape>> v;
    (v.push_back(solid(seeds)), ...);
    return v;
}

std::vector<Real> points(const Csg& c, const Ray& r, bool* start) {
    std::vector<Crossing> xs;
    c.crossings(r, &xs, start);
    std::vector<Real> t;
    for (const auto& x : xs) t.push_back(x.t);
    return t;
}

void expect_same(const Csg& a, const Csg& b, uint64_t seed) {
    Rng rng(seed);
    int nonempty = 0;
    for (int i = 0; i < 500; ++i) {
        // From anywhere around, at a random point of the first node's box.
        Bounds3 box = a.bounds(0);
        Point3 target{box.lo.x + (box.hi.x - box.lo.x) * rng.uniform(),
                      box.lo.y + (box.hi.y - box.lo.y) * rng.uniform(),
                      box.lo.z + (box.hi.z - box.lo.z) * rng.uniform()};
        Point3 o{6 * rng.uniform() - 3, 6 * rng.uniform() - 3, 6 * rng.uniform() - 3};
        Vector3 d = normalize(target - o);
        Ray r(o, d);
        bool sa, sb;
        auto ta = points(a, r, &sa), tb = points(b, r, &sb);
        EXPECT_EQ(sa, sb);
        ASSERT_EQ(ta.size(), tb.size()) << "ray " << i;
        for (size_t k = 0; k < ta.size(); ++k) EXPECT_NEAR(ta[k], tb[k], 1e-9);
        nonempty += !ta.empty();
    }
    EXPECT_GT(nonempty, 50);
}

TEST(Csg, UnionWithItselfIsItself) {
    for (uint64_t s : {1, 2, 3, 4}) {
        auto a = node(CsgOp::kUnion, list(s));
        auto aa = node(CsgOp::kUnion, list(s, s));
        expect_same(*a, *aa, 90 + s);
    }
}

TEST(Csg, DifferenceWithItselfIsEmpty) {
    Rng rng(91);
    for (uint64_t s : {1, 2, 3, 4}) {
        auto d = node(CsgOp::kDifference, list(s, s));
        for (int i = 0; i < 300; ++i) {
            Ray r(Point3(0, 0, 5),
                  normalize(Vector3{rng.uniform() - 0.5, rng.uniform() - 0.5, -2}));
            bool start;
            EXPECT_TRUE(points(*d, r, &start).empty());
            EXPECT_FALSE(start);
        }
    }
}

TEST(Csg, IntersectionCommutes) {
    expect_same(*node(CsgOp::kIntersection, list(100, 101)),
                *node(CsgOp::kIntersection, list(101, 100)), 92);
    expect_same(*node(CsgOp::kIntersection, list(102, 103, 104)),
                *node(CsgOp::kIntersection, list(104, 102, 103)), 93);
}

TEST(Csg, DifferenceDistributesOverUnion) {
    // (A u B) - C == (A - C) u (B - C)
    std::vector<std::unique_ptr<Shape>> l1;
    l1.push_back(node(CsgOp::kUnion, list(11, 12)));
    l1.push_back(solid(13));
    auto lhs = node(CsgOp::kDifference, std::move(l1));
    std::vector<std::unique_ptr<Shape>> r1;
    r1.push_back(node(CsgOp::kDifference, list(11, 13)));
    r1.push_back(node(CsgOp::kDifference, list(12, 13)));
    auto rhs = node(CsgOp::kUnion, std::move(r1));
    expect_same(*lhs, *rhs, 94);
}

TEST(Csg, ALensFocusesWhereTheThickLensFormulaSays) {
    // Biconvex lens: the intersection of two spheres of radius R, thickness d at the
    // axis.
    double R = 2, d = 0.4, n = 1.5;
    std::vector<std::unique_ptr<Shape>> kids;
    kids.push_back(std::make_unique<Sphere>(Transform(), Point3(0, 0, -(R - d / 2)), R));
    kids.push_back(std::make_unique<Sphere>(Transform(), Point3(0, 0, R - d / 2), R));
    Csg lens(CsgOp::kIntersection, std::move(kids));
    lens.id = 0;
    // Paraxial: 1/f = (n-1)(1/R1 - 1/R2 + (n-1) d / (n R1 R2)), R1 = R, R2 = -R; the back
    // focal distance is f (1 - (n-1) d / (n R1)).
    double f = 1 / ((n - 1) * (2 / R - (n - 1) * d / (n * R * R)));
    double bfd = f * (1 - (n - 1) * d / (n * R));
    double h = 0.01;
    Ray r(Point3(0, h, 5), Vector3(0, 0, -1));
    double n1 = 1, n2 = n;
    for (int s = 0; s < 2; ++s) {
        ShapeHit hit;
        ASSERT_TRUE(lens.intersect(r, 0, 1e-9, kInfinity, &hit));
        IsectPoint i;
        lens.fill(r, hit, &i);
        auto t = refract(r.direction, face_forward(i.normal, -r.direction), n1, n2);
        ASSERT_TRUE(t);
        r = Ray(i.point, *t);
        std::swap(n1, n2);
    }
    // Where the ray meets the axis, measured from the back vertex at z = -d/2.
    double t_axis = -r.origin.y / r.direction.y;
    double z = r.at(t_axis).z;
    EXPECT_NEAR(-d / 2 - z, bfd, 0.01 * bfd);
}

TEST(Csg, ACavityHasTwoInterfacesWithNormalsOutOfTheSolid) {
    std::vector<std::unique_ptr<Shape>> kids;
    kids.push_back(std::make_unique<Sphere>(Transform(), Point3(), 2.0));
    kids.push_back(std::make_unique<Sphere>(Transform(), Point3(), 1.0));
    Csg shell(CsgOp::kDifference, std::move(kids));
    shell.id = 0;
    Ray r(Point3(0, 0, 5), Vector3(0, 0, -1));
    std::vector<Crossing> xs;
    bool start;
    shell.crossings(r, &xs, &start);
    ASSERT_EQ(xs.size(), 4u);
    double expect_t[4] = {3, 4, 6, 7};
    // Out of the solid: +z, then toward the cavity's centre (-z... the cavity side), etc.
    double expect_nz[4] = {1, -1, 1, -1};
    for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(xs[k].t, expect_t[k], 1e-12);
        ShapeHit h;
        ASSERT_TRUE(shell.intersect(r, 0, expect_t[k] - 0.5, kInfinity, &h));
        IsectPoint i;
        shell.fill(r, h, &i);
        EXPECT_NEAR(i.geometric_normal.z, expect_nz[k], 1e-12) << k;
    }
}

TEST(Csg, ClosedMeshesCountByParity) {
    // An octahedron mesh minus a small sphere at its centre.
    MeshData m;
    m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    m.indices = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    auto mesh = std::make_unique<TriangleMesh>(Transform(), m);
    EXPECT_TRUE(mesh->closed());
    std::vector<std::unique_ptr<Shape>> kids;
    kids.push_back(std::move(mesh));
    kids.push_back(std::make_unique<Sphere>(Transform(), Point3(), 0.3));
    Csg c(CsgOp::kDifference, std::move(kids));
    Ray r(Point3(0.01, 0.02, 5), Vector3(0, 0, -1));
    bool start;
    auto t = points(c, r, &start);
    ASSERT_EQ(t.size(), 4u);
    EXPECT_NEAR(t[0], 5 - (1 - 0.03), 1e-9);  // octahedron surface |x|+|y|+|z| = 1
    // An open mesh is not a closed solid.
    MeshData open = m;
    open.indices.pop_back();
    EXPECT_FALSE(TriangleMesh(Transform(), open).closed());
}

TEST(Csg, LoaderRejectsOpenChildrenAndKeepsMaterials) {
    std::string head = "version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0]}\n";
    std::string e = test::load_error(head +
                                     "objects:\n  - type: union\n    children:\n      - "
                                     "{type: sphere}\n      - {type: disk}\n");
    EXPECT_NE(e.find("test.yaml:7:9: error: union: a disk is not a closed solid"),
              std::string::npos)
        << e;
    e = test::load_error(head +
                         "objects: [{type: difference, children: [{type: sphere}, {type: "
                         "cylinder, capped: false}]}]\n");
    EXPECT_NE(e.find("a cylinder is not a closed solid"), std::string::npos) << e;
    auto s = test::scene_from(head + R"(
materials: {red: {color: [1, 0, 0]}, blue: {color: [0, 0, 1]}}
objects:
  - type: difference
    material: red
    children:
      - {type: box}
      - {type: sphere, center: [0, 0, 1], radius: 0.8, material: blue}
)");
    s->prepare();
    // At the dent: the cut-out (blue) surface; near a corner: the box (red).
    for (auto [o, expect] : {std::pair{Point3(0, 0, 5), Color(0, 0, 1)},
                             std::pair{Point3(0.95, 0.95, 5), Color(1, 0, 0)}}) {
        Ray r(o, Vector3(0, 0, -1));
        ShapeHit h;
        ASSERT_TRUE(s->intersect(r, 0, kInfinity, &h));
        IsectPoint i;
        s->fill(r, h, &i);
        EXPECT_EQ(i.material->chapter.color->evaluate(i), expect);
        EXPECT_GT(i.geometric_normal.z, 0);  // out of the result, toward the viewer
    }
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

TEST(Csg, AThousandChildUnionRendersLikeItsSpheres) {
    // Disjoint spheres: their union is the spheres themselves.
    std::ostringstream spheres;
    Rng rng(95);
    for (int i = 0; i < 1000; ++i)
        spheres << "      - {type: sphere, radius: 0.04, center: [" << (i % 40) * 0.1 - 2
                << ", " << (i / 40) * 0.1 - 1.2 << ", " << 0.3 * rng.uniform() << "]}\n";
    std::string head = R"(version: 1
image: {width: 64, height: 48}
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 60}
lights: [{type: point, position: [2, 3, 5]}]
objects:
)";
    Image csg =
        test::render_text(head + "  - type: union\n    children:\n" + spheres.str());
    std::string flat = spheres.str();
    for (size_t p; (p = flat.find("      - ")) != std::string::npos;)
        flat.replace(p, 8, "  - ");
    Image plain = test::render_text(head + flat);
    EXPECT_LT(test::max_difference(csg, plain), 1e-9);
}

}  // namespace
}  // namespace snell
