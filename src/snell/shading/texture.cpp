#include "snell/shading/texture.h"

#include <cmath>

namespace snell {

Color CheckerTexture::evaluate(const IsectPoint& isect) const {
    const Point3& p = isect.object_point;
    auto f = [this](double x) { return static_cast<long long>(std::floor(x / scale_)); };
    long long s = f(p.x) + f(p.y) + f(p.z);
    return (s & 1) == 0 ? a_->evaluate(isect) : b_->evaluate(isect);
}

Color StripesTexture::evaluate(const IsectPoint& isect) const {
    long long s = static_cast<long long>(std::floor(isect.object_point.x / scale_));
    return (s & 1) == 0 ? a_->evaluate(isect) : b_->evaluate(isect);
}

ImageTexture::ImageTexture(std::shared_ptr<const Image> image)
    : image_(std::move(image)) {
    Color sum;
    for (const Color& c : image_->pixels) sum += c;
    if (!image_->pixels.empty()) average_ = sum / double(image_->pixels.size());
}

Color ImageTexture::evaluate(const IsectPoint& isect) const {
    return lookup(isect.uv.x, isect.uv.y);
}

Color ImageTexture::lookup(double u, double v) const {
    const Image& im = *image_;
    if (im.pixels.empty() || !std::isfinite(u) || !std::isfinite(v)) return average_;
    // Texel centres at (i + 0.5) / width; v = 0 at the bottom.
    double x = (u - std::floor(u)) * im.width - 0.5;
    double y = (1 - (v - std::floor(v))) * im.height - 0.5;
    double fx = std::floor(x), fy = std::floor(y);
    double ax = x - fx, ay = y - fy;
    auto wrap = [](long long i, int n) { return static_cast<int>(((i % n) + n) % n); };
    int x0 = wrap(static_cast<long long>(fx), im.width), x1 = wrap(x0 + 1, im.width);
    int y0 = wrap(static_cast<long long>(fy), im.height), y1 = wrap(y0 + 1, im.height);
    return (im.at(x0, y0) * (1 - ax) + im.at(x1, y0) * ax) * (1 - ay) +
           (im.at(x0, y1) * (1 - ax) + im.at(x1, y1) * ax) * ay;
}

}  // namespace snell
