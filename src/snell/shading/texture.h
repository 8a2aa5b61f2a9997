// Textures: a colour that varies over a surface. 3D textures (checker, stripes) read the
// hit in object space, image textures read the surface's uv. Any parameter of a
// material may be a texture; a scalar parameter reads one channel (or the mean).
#pragma once

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "snell/geometry/interaction.h"
#include "snell/image/image.h"
#include "snell/math/color.h"
#include "snell/math/transform.h"

namespace snell {

class Texture {
  public:
    virtual ~Texture() = default;
    virtual Color evaluate(const IsectPoint& isect) const = 0;
    // The texture's mean over its domain (for light power and sampling weights).
    virtual Color average() const = 0;
    // Set for a texture that is the same everywhere.
    virtual const Color* constant() const { return nullptr; }
};

using TexturePtr = std::shared_ptr<const Texture>;

class ConstantTexture final : public Texture {
  public:
    explicit ConstantTexture(const Color& c) : c_(c) {}
    Color evaluate(const IsectPoint&) const override { return c_; }
    Color average() const override { return c_; }
    const Color* constant() const override { return &c_; }
    const Color& color() const { return c_; }

  private:
    Color c_;
};

inline TexturePtr constant_texture(const Color& c) {
    return std::make_shared<ConstantTexture>(c);
}

// `a` where floor(x/s) + floor(y/s) + floor(z/s) is even, `b` where it is odd.
class CheckerTexture final : public Texture {
  public:
    CheckerTexture(TexturePtr a, TexturePtr b, double scale)
        : a_(std::move(a)), b_(std::move(b)), scale_(scale) {}
    // Checks in the surface's uv instead (pbrt-v4's 2D checkerboard): `a` where
    // floor(su u + du) + floor(sv v + dv) is even.
    CheckerTexture(TexturePtr a, TexturePtr b, std::array<double, 2> uv_scale,
                   std::array<double, 2> uv_offset)
        : a_(std::move(a)),
          b_(std::move(b)),
          scale_(1),
          uv_(true),
          uv_scale_(uv_scale),
          uv_offset_(uv_offset) {}
    Color evaluate(const IsectPoint& isect) const override;
    Color average() const override { return (a_->average() + b_->average()) * 0.5; }

  private:
    TexturePtr a_, b_;
    double scale_;
    bool uv_ = false;
    std::array<double, 2> uv_scale_{1, 1}, uv_offset_{0, 0};
};

// (1 - amount) a + amount b, amount read as the mean of its channels (pbrt-v4's mix).
// a |n . d| + b (1 - |n . d|), n the surface's geometric normal, d a unit world
// direction (pbrt-v4's directionmix: moss on the tops of stones, dust on ledges).
class DirectionMixTexture final : public Texture {
  public:
    DirectionMixTexture(TexturePtr a, TexturePtr b, const Vector3& unit_direction)
        : a_(std::move(a)), b_(std::move(b)), d_(unit_direction) {}
    Color evaluate(const IsectPoint& isect) const override {
        double t = std::min(1.0, absdot(Vector3(isect.geometric_normal), d_));
        Color c;
        if (t > 0) c += a_->evaluate(isect) * t;
        if (t < 1) c += b_->evaluate(isect) * (1 - t);
        return c;
    }
    // Over every direction a normal can face, |n . d| averages 1/2.
    Color average() const override { return (a_->average() + b_->average()) * 0.5; }

  private:
    TexturePtr a_, b_;
    Vector3 d_;
};

class MixTexture final : public Texture {
  public:
    MixTexture(TexturePtr a, TexturePtr b, TexturePtr amount)
        : a_(std::move(a)), b_(std::move(b)), amount_(std::move(amount)) {}
    Color evaluate(const IsectPoint& isect) const override {
        double t = amount_->evaluate(isect).average();
        return a_->evaluate(isect) * (1 - t) + b_->evaluate(isect) * t;
    }
    Color average() const override {
        double t = amount_->average().average();
        return a_->average() * (1 - t) + b_->average() * t;
    }

  private:
    TexturePtr a_, b_, amount_;
};

// `a` where floor(x/s) is even.
class StripesTexture final : public Texture {
  public:
    StripesTexture(TexturePtr a, TexturePtr b, double scale)
        : a_(std::move(a)), b_(std::move(b)), scale_(scale) {}
    Color evaluate(const IsectPoint& isect) const override;
    Color average() const override { return (a_->average() + b_->average()) * 0.5; }

  private:
    TexturePtr a_, b_;
    double scale_;
};

// A linear-RGB image (8-bit files are decoded from sRGB), bilinearly filtered, repeating;
// v = 0 is the image's bottom row, as in OBJ and glTF-from-OBJ conventions.
class ImageTexture final : public Texture {
  public:
    explicit ImageTexture(std::shared_ptr<const Image> image);
    Color evaluate(const IsectPoint& isect) const override;
    Color average() const override { return average_; }
    Color lookup(double u, double v) const;

  private:
    std::shared_ptr<const Image> image_;
    Color average_;
};

// An image sampled as glTF samples it: (s, t) = (u, 1 - v), so that t = 0 is the image's
// top row (a glTF mesh's v is stored flipped, which keeps dp/dv pointing up the image for
// normal maps), then an affine map of (s, t) (KHR_texture_transform: s' = m[0] s + m[1] t
// + m[2], t' = m[3] s + m[4] t + m[5]), bilinear, each axis repeating, clamped to the
// edge texels or mirrored.
// kBlack: texels outside the image are black (pbrt-v4's "black" wrap). kOctahedral:
// both axes at once, for an image in the octahedral equal-area layout: a texel past an
// edge is the one the sphere puts there, across the edge mirrored about the edge's
// middle (pbrt-v4's "octahedralsphere").
enum class TextureWrap { kRepeat, kClamp, kMirror, kBlack, kOctahedral };
class MappedImageTexture final : public Texture {
  public:
    MappedImageTexture(std::shared_ptr<const Image> image,
                       const std::array<double, 6>& st, TextureWrap wrap_s,
                       TextureWrap wrap_t);
    Color evaluate(const IsectPoint& isect) const override;
    Color average() const override { return average_; }
    Color lookup(double s, double t) const;  // after the map, before wrapping

  private:
    std::shared_ptr<const Image> image_;
    std::array<double, 6> st_;
    TextureWrap wrap_s_, wrap_t_;
    Color average_;
};

// a * b channel by channel (a glTF factor times its texture).
class ProductTexture final : public Texture {
  public:
    ProductTexture(TexturePtr a, TexturePtr b) : a_(std::move(a)), b_(std::move(b)) {}
    Color evaluate(const IsectPoint& isect) const override {
        return a_->evaluate(isect) * b_->evaluate(isect);
    }
    // Exact when either is constant (the product's mean otherwise needs both at once).
    Color average() const override { return a_->average() * b_->average(); }

  private:
    TexturePtr a_, b_;
};

// inner * scale + offset channel by channel (a glTF normal map's scale on x and y; an
// image's scale and inversion), optionally clamped at 0.
class AffineTexture final : public Texture {
  public:
    AffineTexture(TexturePtr inner, const Color& scale, const Color& offset,
                  bool clamp_zero = false)
        : inner_(std::move(inner)), scale_(scale), offset_(offset), clamp_(clamp_zero) {}
    Color evaluate(const IsectPoint& isect) const override {
        return adjust(inner_->evaluate(isect));
    }
    Color average() const override { return adjust(inner_->average()); }

  private:
    Color adjust(const Color& c) const {
        Color r = c * scale_ + offset_;
        if (clamp_) r = {std::max(0.0, r.r), std::max(0.0, r.g), std::max(0.0, r.b)};
        return r;
    }
    TexturePtr inner_;
    Color scale_, offset_;
    bool clamp_;
};

// Per-vertex colours of a triangle mesh (glTF's COLOR_0): each face's three corner
// colours, blended by the hit's barycentrics; faces are the mesh's primitives.
class VertexColorTexture final : public Texture {
  public:
    explicit VertexColorTexture(
        std::shared_ptr<const std::vector<std::array<Color, 3>>> c);
    Color evaluate(const IsectPoint& isect) const override;
    Color average() const override { return average_; }

  private:
    std::shared_ptr<const std::vector<std::array<Color, 3>>> corners_;
    Color average_{1};
};

// An image read at (su u + du, sv v + dv) of the surface's uv (pbrt-v4's uv mapping, an
// MTL map's -s and -o), wrapping as `wrap` says: an ImageTexture when nothing moves it
// and it repeats, else a MappedImageTexture.
TexturePtr uv_image_texture(std::shared_ptr<const Image> image,
                            const std::array<double, 2>& scale,
                            const std::array<double, 2>& offset, TextureWrap wrap);

// Another texture looked up at coordinates projected from the hit point (pbrt-v4's
// TextureMapping2D): the point in the texture's frame (`texture_from_world`), then
// planar: (du + p.v1, dv + p.v2); spherical: (theta / pi, phi / 2 pi) of the direction
// to the point; cylindrical: ((pi + atan2(y, x)) / 2 pi, z). Those become the inner
// texture's (u, v).
enum class Projection { kPlanar, kSpherical, kCylindrical };
class ProjectedTexture final : public Texture {
  public:
    ProjectedTexture(TexturePtr inner, Projection kind,
                     const Transform& texture_from_world, const Vector3& v1 = {1, 0, 0},
                     const Vector3& v2 = {0, 1, 0}, double du = 0, double dv = 0)
        : inner_(std::move(inner)),
          kind_(kind),
          xf_(texture_from_world),
          v1_(v1),
          v2_(v2),
          du_(du),
          dv_(dv) {}
    Color evaluate(const IsectPoint& isect) const override;
    Color average() const override { return inner_->average(); }
    Point2 project(const Point3& world) const;

  private:
    TexturePtr inner_;
    Projection kind_;
    Transform xf_;
    Vector3 v1_, v2_;
    double du_, dv_;
};

// A scalar parameter: one channel of a texture, or the mean of the three (channel -1).
struct FloatTexture {
    TexturePtr texture;
    int channel = -1;

    FloatTexture() = default;
    FloatTexture(double v) : texture(constant_texture(Color(v))) {}
    FloatTexture(TexturePtr t, int c = -1) : texture(std::move(t)), channel(c) {}
    explicit operator bool() const { return texture != nullptr; }
    double evaluate(const IsectPoint& isect) const {
        return pick(texture->evaluate(isect));
    }
    double average() const { return pick(texture->average()); }
    // The value when constant, else nothing.
    const Color* constant() const { return texture->constant(); }
    double pick(const Color& c) const { return channel < 0 ? c.average() : c[channel]; }
};

}  // namespace snell
