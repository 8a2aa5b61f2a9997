// Textures: a colour that varies over a surface. 3D textures (checker, stripes) read the
// hit in object space, image textures read the surface's uv. Any parameter of a
// material may be a texture; a scalar parameter reads one channel (or the mean).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "snell/geometry/interaction.h"
#include "snell/image/image.h"
#include "snell/math/color.h"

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
    Color evaluate(const IsectPoint& isect) const override;
    Color average() const override { return (a_->average() + b_->average()) * 0.5; }

  private:
    TexturePtr a_, b_;
    double scale_;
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
