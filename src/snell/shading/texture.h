// Textures: a colour that varies over a surface. 3D textures (checker, stripes) read the
// hit in object space, image textures read the surface's uv.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "snell/geometry/interaction.h"
#include "snell/math/color.h"

namespace snell {

class Texture {
  public:
    virtual ~Texture() = default;
    virtual Color evaluate(const IsectPoint& isect) const = 0;
};

class ConstantTexture final : public Texture {
  public:
    explicit ConstantTexture(const Color& c) : c_(c) {}
    Color evaluate(const IsectPoint&) const override { return c_; }
    const Color& color() const { return c_; }

  private:
    Color c_;
};

// `a` where floor(x/s) + floor(y/s) + floor(z/s) is even, `b` where it is odd.
class CheckerTexture final : public Texture {
  public:
    CheckerTexture(std::shared_ptr<Texture> a, std::shared_ptr<Texture> b, double scale)
        : a_(std::move(a)), b_(std::move(b)), scale_(scale) {}
    Color evaluate(const IsectPoint& isect) const override;

  private:
    std::shared_ptr<Texture> a_, b_;
    double scale_;
};

// `a` where floor(x/s) is even.
class StripesTexture final : public Texture {
  public:
    StripesTexture(std::shared_ptr<Texture> a, std::shared_ptr<Texture> b, double scale)
        : a_(std::move(a)), b_(std::move(b)), scale_(scale) {}
    Color evaluate(const IsectPoint& isect) const override;

  private:
    std::shared_ptr<Texture> a_, b_;
    double scale_;
};

// A linear-RGB image (8-bit files are decoded from sRGB), bilinearly filtered, repeating;
// v = 0 is the image's bottom row, as in OBJ and glTF-from-OBJ conventions.
struct Image {
    int width = 0, height = 0;
    std::vector<Color> pixels;  // row-major, top row first
    const Color& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

class ImageTexture final : public Texture {
  public:
    explicit ImageTexture(std::shared_ptr<const Image> image)
        : image_(std::move(image)) {}
    Color evaluate(const IsectPoint& isect) const override;
    Color lookup(double u, double v) const;

  private:
    std::shared_ptr<const Image> image_;
};

}  // namespace snell
