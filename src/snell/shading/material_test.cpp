// Materials at a hit: the shading frame under normal and bump maps, and the chapter's
// material read as lobes.
#include "snell/shading/material.h"

#include <gtest/gtest.h>

#include <cmath>

#include "snell/shading/fresnel.h"

namespace snell {
namespace {

// A hit on the plane z = 0 with the standard parameterization: p = (u, v, 0).
IsectPoint plane_hit(double u, double v) {
    IsectPoint i;
    i.point = {u, v, 0};
    i.uv = {u, v};
    i.normal = i.geometric_normal = Normal3(0, 0, 1);
    i.dpdu = {1, 0, 0};
    i.dpdv = {0, 1, 0};
    return i;
}

// h(u, v) = a u + b v, as a texture of the hit's uv.
class LinearHeight final : public Texture {
  public:
    LinearHeight(double a, double b) : a_(a), b_(b) {}
    Color evaluate(const IsectPoint& i) const override {
        return Color(a_ * i.uv.x + b_ * i.uv.y);
    }
    Color average() const override { return Color(0); }

  private:
    double a_, b_;
};

TEST(Material, BumpMapsTiltTheShadingNormalByTheHeightsSlope) {
    // A height field of slope (a, b) over the plane: the surface (u, v, a u + b v) has
    // the normal (-a, -b, 1) / |(-a, -b, 1)|.
    DiffuseMaterial m(constant_texture(Color(0.5)));
    m.bump = FloatTexture(std::make_shared<LinearHeight>(0.3, -0.6));
    Bsdf b = make_bsdf(m, plane_hit(0.2, 0.7), {});
    Vector3 n = b.frame().z, expect = normalize(Vector3(-0.3, 0.6, 1));
    EXPECT_NEAR(n.x, expect.x, 1e-6);
    EXPECT_NEAR(n.y, expect.y, 1e-6);
    EXPECT_NEAR(n.z, expect.z, 1e-6);
    // The geometric normal is the surface's own.
    EXPECT_EQ(b.geometric_normal(), Normal3(0, 0, 1));
}

TEST(Material, NormalMapsAreReadInTheTangentFrame) {
    DiffuseMaterial m(constant_texture(Color(0.5)));
    // (0.5, 0.5, 1) is the unperturbed normal.
    m.normal_map = constant_texture(Color(0.5, 0.5, 1));
    Vector3 n = make_bsdf(m, plane_hit(0, 0), {}).frame().z;
    EXPECT_NEAR(n.z, 1, 1e-12);
    // (0.5 + 0.5 / sqrt 2, 0.5, 0.5 + 0.5 / sqrt 2): tilted 45 degrees toward dp/du.
    double c = 0.5 + 0.5 * std::sqrt(0.5);
    m.normal_map = constant_texture(Color(c, 0.5, c));
    n = make_bsdf(m, plane_hit(0, 0), {}).frame().z;
    EXPECT_NEAR(n.x, std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(n.z, std::sqrt(0.5), 1e-12);
}

TEST(Material, NormalMapsFollowMirroredUvsInTheUvFrame) {
    // A map tilting 45 degrees toward its second axis, on uvs mirrored in u (dp/du
    // along -x, dp/dv along +y): in the tangent frame (pbrt-v4's) that axis is
    // n x dp/du = -y; in the uv frame (glTF's) it is dp/dv's side, +y.
    DiffuseMaterial m(constant_texture(Color(0.5)));
    double c = 0.5 + 0.5 * std::sqrt(0.5);
    m.normal_map = constant_texture(Color(0.5, c, c));
    IsectPoint mirrored = plane_hit(0, 0);
    mirrored.dpdu = {-1, 0, 0};
    EXPECT_NEAR(make_bsdf(m, mirrored, {}).frame().z.y, -std::sqrt(0.5), 1e-12);
    m.normal_map_uv_frame = true;
    EXPECT_NEAR(make_bsdf(m, mirrored, {}).frame().z.y, std::sqrt(0.5), 1e-12);
    // Unmirrored uvs read the same in both frames.
    EXPECT_NEAR(make_bsdf(m, plane_hit(0, 0), {}).frame().z.y, std::sqrt(0.5), 1e-12);
    m.normal_map_uv_frame = false;
    EXPECT_NEAR(make_bsdf(m, plane_hit(0, 0), {}).frame().z.y, std::sqrt(0.5), 1e-12);
}

TEST(Material, TheChaptersGlassIsADielectricWeightedByReflectAndTransmit) {
    // reflect: 0.5, transmit: 1, ior 1.5: at normal incidence the mirror carries
    // 0.5 R, R = 0.04, and the refraction (1 - R) / ior^2 of radiance.
    PhongMaterial m;
    m.chapter.diffuse = 0;
    m.chapter.reflect = Color(0.5);
    m.chapter.transmit = Color(1);
    m.chapter.ior = 1.5;
    Bsdf b = make_bsdf(m, plane_hit(0, 0), {});
    double R = fresnel_dielectric(1, 1, 1.5);
    Vector3 wo(0, 0, 1);
    double reflected = 0, transmitted = 0;
    for (double uc : {0.001, 0.999}) {
        auto s = b.sample(wo, uc, {0.5, 0.5});
        ASSERT_TRUE(s);
        EXPECT_TRUE(s->specular());
        // A delta lobe's f cos is its share of the light (pdf: the chance of this one).
        double e = s->f.r * std::abs(s->wi.z);
        (s->wi.z > 0 ? reflected : transmitted) = e;
    }
    EXPECT_NEAR(reflected, 0.5 * R, 1e-12);
    EXPECT_NEAR(transmitted, (1 - R) / (1.5 * 1.5), 1e-12);
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// pbrt-v4's path regularization: a smooth or nearly smooth microfacet lobe widens to
// alpha min(max(2 alpha, 0.1), 0.3); rough lobes (alpha >= 0.3) stay as they are.
TEST(Material, RegularizationWidensNearSpecularLobesOnly) {
    MaterialContext plain, reg;
    reg.regularize = true;
    IsectPoint at = plane_hit(0.3, 0.4);
    Vector3 wo = normalize(Vector3(0.3, 0.1, 1));
    DielectricMaterial glass(1.5, FloatTexture(0.0), FloatTexture(0.0), false, nullptr);
    EXPECT_FALSE(make_bsdf(glass, at, plain).has_non_specular());
    Bsdf widened = make_bsdf(glass, at, reg);
    EXPECT_TRUE(widened.has_non_specular());
    // The widened lobe is the one of alpha 0.1: the same values in every direction.
    DielectricMaterial rough01(1.5, FloatTexture(0.1), FloatTexture(0.1), false, nullptr);
    Bsdf ref = make_bsdf(rough01, at, plain);
    for (const Vector3& wi :
         {Vector3(-0.2, 0.05, 1), Vector3(0.4, -0.3, -1), Vector3(-0.1, 0.1, -1)}) {
        double p1, p2;
        Color a = widened.eval(wo, normalize(wi), &p1, TransportMode::kRadiance,
                               SampleLobes::kAll);
        Color b =
            ref.eval(wo, normalize(wi), &p2, TransportMode::kRadiance, SampleLobes::kAll);
        EXPECT_NEAR(a.g, b.g, 1e-12 * (1 + b.g));
        EXPECT_NEAR(p1, p2, 1e-12 * (1 + p2));
    }
    // A conductor of alpha 0.5 is rough already: unchanged.
    ConductorMaterial metal(constant_texture(Color(0.2)), constant_texture(Color(3)),
                            FloatTexture(0.5), FloatTexture(0.5));
    Vector3 wi = normalize(Vector3(-0.2, 0.3, 1));
    double p1, p2;
    Color a = make_bsdf(metal, at, reg)
                  .eval(wo, wi, &p1, TransportMode::kRadiance, SampleLobes::kAll);
    Color b = make_bsdf(metal, at, plain)
                  .eval(wo, wi, &p2, TransportMode::kRadiance, SampleLobes::kAll);
    EXPECT_EQ(a.r, b.r);
    EXPECT_EQ(p1, p2);
}

}  // namespace
}  // namespace snell
