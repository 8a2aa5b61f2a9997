// Light sources. Each light serves two models:
// - the chapter's local model (sample_count / sample): the Whitted integrator's E =
//   color * intensity * attenuation toward a point, with no density;
// - light transport (pbrt-v4's Light interface): sample_li gives the incident radiance,
//   its direction and the density of having chosen it (solid angle, or 1 for delta
//   lights), pdf_li the density of a given direction, L the radiance of an emitting
//   surface a ray hit, Le that of an environment a ray escaped to.
// Under the physically based integrators `color * intensity` is a radiometric quantity
// (radiant intensity of point and spot lights, irradiance of a directional light,
// radiance of area lights and environments) and falloff is the inverse square law.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "snell/geometry/interaction.h"
#include "snell/math/bounds.h"
#include "snell/math/color.h"
#include "snell/math/transform.h"
#include "snell/math/vector.h"
#include "snell/spectrum/wavelengths.h"

namespace snell {

class Shape;
struct ShapeSample;
class Material;
struct Image;
class Distribution2D;

// What a point being shaded receives from one light sample (the chapter's model).
struct LightSample {
    Vector3 wi;       // unit, from the shaded point toward the light
    double distance;  // to the light; infinite for directional lights
    Color radiance;   // E = color * intensity * attenuation (per sample)
};

enum class LightType {
    kDeltaPosition,   // point, spot
    kDeltaDirection,  // directional
    kArea,            // an emitting surface
    kInfinite,        // an environment
};

// The point that receives light: position and (for surfaces) normal.
struct LightSampleContext {
    Point3 p;
    Normal3 n;  // geometric normal; zero for a point in a medium
};

struct LightLiSample {
    Color L;          // incident radiance (delta lights: its intensity over d^2)
    Vector3 wi;       // unit, toward the light
    double pdf = 0;   // solid angle; 1 for delta lights
    Point3 p_light;   // the point on the light (far away for infinite lights)
    double distance;  // to p_light; infinite for directional and environment lights
    // Area lights: the point's shading (emitting) and geometric normals; zero otherwise.
    Normal3 n_light{0, 0, 0}, ng_light{0, 0, 0};
};

// A ray leaving a light (pbrt's Light::SampleLe), for paths traced from the lights: the
// radiance it carries, the density of its origin (area, or over a disk across the
// scene for directional and environment light) and of its direction (solid angle; 1 for
// a delta direction).
struct LightLeSample {
    Ray ray;
    Color L;
    double pdf_pos = 0, pdf_dir = 0;
    Normal3 n{0, 0, 0}, ng{0, 0, 0};  // area lights: the emitting and geometric normals
};

// What a light BVH knows of a light (pbrt-v4's LightBounds): where it is, the cone of
// directions its surface normals span (axis w, half-angle theta_o) and how far past them
// it emits (theta_e), and its power.
struct LightBounds {
    Bounds3 bounds;
    Vector3 w{0, 0, 1};
    double phi = 0;
    double cos_theta_o = 1, cos_theta_e = 0;
    bool two_sided = false;
    // An estimate of the light's contribution at p (normal n, zero in a medium).
    double importance(const Point3& p, const Normal3& n) const;
    // Caches the bounds' centre and radius and the cone's sine, which importance()
    // otherwise recomputes each call.
    void prepare();
    Point3 center_;
    double radius2_ = -1, diag_half_ = 0, sin_theta_o_ = 0;
};
LightBounds unite(const LightBounds& a, const LightBounds& b);

// 1 / (c + l d + q d^2).
struct Attenuation {
    double constant = 1, linear = 0, quadratic = 0;
    double at(double d) const { return 1 / (constant + linear * d + quadratic * d * d); }
    bool is_default() const { return constant == 1 && linear == 0 && quadratic == 0; }
};

class Light {
  public:
    explicit Light(LightType type) : type_(type) {}
    virtual ~Light() = default;
    LightType type() const { return type_; }
    bool is_delta() const {
        return type_ == LightType::kDeltaPosition || type_ == LightType::kDeltaDirection;
    }

    // --- the chapter's local model ---
    // Number of samples the Whitted integrator takes (area lights: `samples`); 0 for a
    // light it does not see.
    virtual int sample_count() const { return 0; }
    // Sample k of sample_count(), jittered by (u1, u2) in [0,1)^2; false if the light
    // sends nothing toward p.
    virtual bool sample(const Point3&, int, double, double, LightSample*) const {
        return false;
    }

    // --- light transport ---
    virtual std::optional<LightLiSample> sample_li(const LightSampleContext& ctx,
                                                   Point2 u) const = 0;
    // Density of sample_li choosing direction wi, which reaches the light at `on_light`
    // (the surface hit for area lights; null for the others).
    virtual double pdf_li(const LightSampleContext& ctx, const Vector3& wi,
                          const IsectPoint* on_light) const = 0;
    // Radiance an area light's surface emits at `on_light` toward w.
    virtual Color L(const IsectPoint&, const Vector3&) const { return {}; }
    // Radiance of an infinite light arriving along -ray.direction.
    virtual Color Le(const Ray&) const { return {}; }
    // Emitted power (for choosing lights in proportion to it).
    virtual Color power() const = 0;
    // A ray leaving the light from (u1, u2); nothing where the light emits no ray there.
    virtual std::optional<LightLeSample> sample_le(Point2 /*u1*/, Point2 /*u2*/,
                                                   double /*time*/) const {
        return std::nullopt;
    }
    // The densities sample_le has for a ray leaving `origin` along unit `w` (for an area
    // light `on_light` is that point of its surface; null for the others).
    virtual void pdf_le(const Point3& /*origin*/, const Vector3& /*w*/,
                        const IsectPoint* /*on_light*/, double* pdf_pos,
                        double* pdf_dir) const {
        *pdf_pos = *pdf_dir = 0;
    }
    // For the light BVH; nothing for infinite lights.
    virtual std::optional<LightBounds> bounds() const { return std::nullopt; }
    // Called once the scene is known (infinite lights need its extent).
    virtual void preprocess(const Bounds3& /*scene_bounds*/) {}

    // --- spectral rendering ---
    // The light's radiance at the wavelengths, from a value its methods above returned:
    // an RGB light's value as an illuminant spectrum (times D65); a light with a
    // spectrum (set_spectrum) gives that spectrum, tinted and scaled as the value is.
    virtual Color spectral(const Color& value, const SampledWavelengths& lambda) const;
    // Emits `s` (of luminance 1) tinted by `tint` (colour times intensity); `rgb` is the
    // value the light was made with (tint times the spectrum's sRGB), whose ratio to
    // what the light returns is its falloff.
    void set_spectrum(SpectrumPtr s, const Color& tint, const Color& rgb) {
        spectrum_ = std::move(s), tint_ = tint, rgb_ = rgb;
    }
    bool has_spectrum() const { return spectrum_ != nullptr; }
    const SpectrumPtr& spectrum() const { return spectrum_; }
    // The sRGB the light's spectrum contributes (its colour at luminance 1).
    Color spectrum_rgb() const;

    // Where the scene file set a key that only the chapter's model reads (attenuation),
    // as "file:line:column", for the error a physically based render reports.
    std::string local_model_only;
    uint32_t index = 0;  // in the scene's list of transport lights (set by the scene)

  protected:
    LightType type_;

  private:
    SpectrumPtr spectrum_;
    Color tint_, rgb_;
};

class PointLight final : public Light {
  public:
    PointLight(const Point3& p, const Color& e, Attenuation a)
        : Light(LightType::kDeltaPosition), p_(p), e_(e), att_(a) {}
    int sample_count() const override { return 1; }
    bool sample(const Point3& p, int, double, double, LightSample* s) const override;
    std::optional<LightLiSample> sample_li(const LightSampleContext& ctx,
                                           Point2 u) const override;
    double pdf_li(const LightSampleContext&, const Vector3&,
                  const IsectPoint*) const override {
        return 0;
    }
    Color power() const override { return e_ * (4 * kPi); }
    std::optional<LightLeSample> sample_le(Point2 u1, Point2 u2,
                                           double time) const override;
    void pdf_le(const Point3& origin, const Vector3& w, const IsectPoint* on_light,
                double* pdf_pos, double* pdf_dir) const override;
    std::optional<LightBounds> bounds() const override;

  private:
    Point3 p_;
    Color e_;
    Attenuation att_;
};

class DirectionalLight final : public Light {
  public:
    // `direction`: the way the light travels.
    DirectionalLight(const Vector3& direction, const Color& e)
        : Light(LightType::kDeltaDirection), to_light_(-normalize(direction)), e_(e) {}
    int sample_count() const override { return 1; }
    bool sample(const Point3& p, int, double, double, LightSample* s) const override;
    std::optional<LightLiSample> sample_li(const LightSampleContext& ctx,
                                           Point2 u) const override;
    double pdf_li(const LightSampleContext&, const Vector3&,
                  const IsectPoint*) const override {
        return 0;
    }
    Color power() const override { return e_ * (kPi * scene_radius_ * scene_radius_); }
    std::optional<LightLeSample> sample_le(Point2 u1, Point2 u2,
                                           double time) const override;
    void pdf_le(const Point3& origin, const Vector3& w, const IsectPoint* on_light,
                double* pdf_pos, double* pdf_dir) const override;
    void preprocess(const Bounds3& b) override;

    // The disk light paths start on: across the scene's bounding sphere.
    const Point3& center() const { return center_; }
    double radius() const { return scene_radius_; }

  private:
    Vector3 to_light_;
    Color e_;
    double scene_radius_ = 1;
    Point3 center_;
};

// A point light restricted to a cone of half-angle `angle` about `direction`, with
// Warn's falloff cos(phi)^falloff inside it, or, given an inner half-angle, pbrt-v4's
// profile: full inside the inner cone, a smoothstep in cos(phi) down to 0 at the outer.
class SpotLight final : public Light {
  public:
    SpotLight(const Point3& p, const Vector3& direction, double angle_deg, double falloff,
              const Color& e, Attenuation a, double inner_deg = -1);
    int sample_count() const override { return 1; }
    bool sample(const Point3& p, int, double, double, LightSample* s) const override;
    std::optional<LightLiSample> sample_li(const LightSampleContext& ctx,
                                           Point2 u) const override;
    double pdf_li(const LightSampleContext&, const Vector3&,
                  const IsectPoint*) const override {
        return 0;
    }
    Color power() const override;
    std::optional<LightLeSample> sample_le(Point2 u1, Point2 u2,
                                           double time) const override;
    void pdf_le(const Point3& origin, const Vector3& w, const IsectPoint* on_light,
                double* pdf_pos, double* pdf_dir) const override;
    std::optional<LightBounds> bounds() const override;

  private:
    double profile(double cos) const;
    Point3 p_;
    Vector3 axis_;
    double cos_angle_, falloff_;
    double cos_inner_ = 2;  // above 1: Warn's falloff instead
    Color e_;
    Attenuation att_;
};

// The chapter's rectangular light: corner + s u + t v, (s, t) in [0,1]^2. For the local
// model one sample is its centre (hard shadows) and n samples are stratified jittered
// points, each carrying E / n (soft shadows). Under light transport it is a surface
// that emits radiance color * intensity toward u x v (both sides when two_sided): the
// scene adds that surface (Scene::prepare) and a ShapeLight over it.
class AreaLight final : public Light {
  public:
    AreaLight(const Point3& corner, const Vector3& u, const Vector3& v, const Color& e,
              int samples, Attenuation a, bool two_sided);
    int sample_count() const override { return samples_; }
    bool sample(const Point3& p, int k, double u1, double u2,
                LightSample* s) const override;
    // The light itself does not take part in light transport: its surface does.
    std::optional<LightLiSample> sample_li(const LightSampleContext&,
                                           Point2) const override {
        return std::nullopt;
    }
    double pdf_li(const LightSampleContext&, const Vector3&,
                  const IsectPoint*) const override {
        return 0;
    }
    Color power() const override { return {}; }

    const Point3& corner() const { return corner_; }
    const Vector3& u() const { return u_; }
    const Vector3& v() const { return v_; }
    const Color& radiance() const { return e_; }
    bool two_sided() const { return two_sided_; }

  private:
    Point3 corner_;
    Vector3 u_, v_;
    Color e_;
    int samples_, nx_, ny_;
    Attenuation att_;
    bool two_sided_;
};

// One emitting primitive of a shape (a sphere, one triangle of a mesh, a rectangle...),
// possibly inside instances: sampled by the shape's own sample_toward, with radiance
// from its material's emission. `world_from_shape` carries the instances' transforms.
class ShapeLight final : public Light {
  public:
    ShapeLight(const Shape* shape, uint32_t prim, const Material* material,
               std::shared_ptr<const Transform> world_from_shape);
    std::optional<LightLiSample> sample_li(const LightSampleContext& ctx,
                                           Point2 u) const override;
    double pdf_li(const LightSampleContext& ctx, const Vector3& wi,
                  const IsectPoint* on_light) const override;
    Color L(const IsectPoint& on_light, const Vector3& w) const override;
    Color power() const override;
    std::optional<LightLeSample> sample_le(Point2 u1, Point2 u2,
                                           double time) const override;
    void pdf_le(const Point3& origin, const Vector3& w, const IsectPoint* on_light,
                double* pdf_pos, double* pdf_dir) const override;
    std::optional<LightBounds> bounds() const override;
    // As the surface's material emits (spectral_emission).
    Color spectral(const Color& value, const SampledWavelengths& lambda) const override;

  private:
    // A point on the light, in world space, with its density in solid angle at ref.
    std::optional<ShapeSample> sample_world(const Point3& ref, Point2 u) const;
    IsectPoint to_shape_frame(const IsectPoint& world) const;
    void to_world(IsectPoint* isect) const;

    const Shape* shape_;
    uint32_t prim_;
    const Material* material_;
    std::shared_ptr<const Transform> xf_;  // null: the shape is in world space
    Transform inv_;
    bool similar_ = true;  // xf_ keeps angles (solid angles carry over unchanged)
    double area_ = 0;
};

// Radiance from every direction at infinity: constant, or an equirectangular image (+y
// up, the image centre toward -z, u increasing to the right as seen from inside),
// rotated about +y, times color * intensity. An image is importance-sampled by a
// piecewise-constant density over its pixels.
// How an environment image covers the sphere of directions (in the map's own frame):
// equirectangular (latitude-longitude: +y up, the image's centre toward -z, u to the
// right as seen from inside) or pbrt-v4's octahedral equal-area square (+z at the
// centre, warp.h), looked up at the nearest texel as pbrt-v4 does.
enum class EnvMapping { kEquirect, kEqualArea };

class EnvironmentLight final : public Light {
  public:
    // world_from_map orients the map: a rotation, possibly with a reflection and a
    // uniform scale (directions are normalized after it).
    EnvironmentLight(const Color& scale, std::shared_ptr<const Image> image,
                     const Transform& world_from_map,
                     EnvMapping mapping = EnvMapping::kEquirect);
    EnvironmentLight(const Color& scale, std::shared_ptr<const Image> image,
                     double rotate_y_deg)
        : EnvironmentLight(scale, std::move(image),
                           Transform::rotate(rotate_y_deg, Vector3(0, 1, 0))) {}
    ~EnvironmentLight() override;
    std::optional<LightLiSample> sample_li(const LightSampleContext& ctx,
                                           Point2 u) const override;
    double pdf_li(const LightSampleContext& ctx, const Vector3& wi,
                  const IsectPoint* on_light) const override;
    Color Le(const Ray& ray) const override;
    Color power() const override;
    std::optional<LightLeSample> sample_le(Point2 u1, Point2 u2,
                                           double time) const override;
    void pdf_le(const Point3& origin, const Vector3& w, const IsectPoint* on_light,
                double* pdf_pos, double* pdf_dir) const override;
    void preprocess(const Bounds3& b) override;
    // The radiance that arrives travelling along -dir, i.e. Le of a ray of direction dir.
    Color radiance(const Vector3& dir) const;
    // The sphere around the scene that light paths from the environment start on.
    const Point3& center() const { return center_; }
    double radius() const { return radius_; }

  private:
    Vector3 to_local(const Vector3& w) const;
    Vector3 to_world(const Vector3& w) const;
    // The map's (u, v) in [0, 1]^2 of a direction in its frame, and back; the density
    // of directions per unit (u, v) area at a direction.
    Point2 map_uv(const Vector3& local) const;
    Color lookup(const Point2& uv) const;
    Color scale_;
    std::shared_ptr<const Image> image_;
    std::unique_ptr<Distribution2D> dist_;
    Transform world_from_map_;
    EnvMapping mapping_;
    Point3 center_;
    double radius_ = 1;
};

}  // namespace snell
