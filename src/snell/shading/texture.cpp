#include "snell/shading/texture.h"

#include <algorithm>
#include <cmath>

namespace snell {

Color CheckerTexture::evaluate(const IsectPoint& isect) const {
    if (uv_) {
        double s = uv_scale_[0] * isect.uv.x + uv_offset_[0],
               t = uv_scale_[1] * isect.uv.y + uv_offset_[1];
        if (!std::isfinite(s) || !std::isfinite(t)) return average();
        long long k = static_cast<long long>(std::floor(std::clamp(s, -1e15, 1e15))) +
                      static_cast<long long>(std::floor(std::clamp(t, -1e15, 1e15)));
        return (k & 1) == 0 ? a_->evaluate(isect) : b_->evaluate(isect);
    }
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

MappedImageTexture::MappedImageTexture(std::shared_ptr<const Image> image,
                                       const std::array<double, 6>& st,
                                       TextureWrap wrap_s, TextureWrap wrap_t)
    : image_(std::move(image)), st_(st), wrap_s_(wrap_s), wrap_t_(wrap_t) {
    Color sum;
    for (const Color& c : image_->pixels) sum += c;
    if (!image_->pixels.empty()) average_ = sum / double(image_->pixels.size());
}

Color MappedImageTexture::evaluate(const IsectPoint& isect) const {
    double s = isect.uv.x, t = 1 - isect.uv.y;
    return lookup(st_[0] * s + st_[1] * t + st_[2], st_[3] * s + st_[4] * t + st_[5]);
}

Color MappedImageTexture::lookup(double s, double t) const {
    const Image& im = *image_;
    if (im.pixels.empty() || !std::isfinite(s) || !std::isfinite(t)) return average_;
    // Past 2^40 texels the coordinate has no fractional part left: the average is as
    // good an answer and keeps the index arithmetic in range.
    if (std::abs(s) > 1e12 || std::abs(t) > 1e12) return average_;
    auto index = [](long long i, int n, TextureWrap w) {
        switch (w) {
            case TextureWrap::kBlack:
                return i < 0 || i >= n ? -1 : static_cast<int>(i);
            case TextureWrap::kClamp:
                return static_cast<int>(std::clamp<long long>(i, 0, n - 1));
            case TextureWrap::kMirror: {
                long long m = ((i % (2LL * n)) + 2LL * n) % (2LL * n);
                return static_cast<int>(m < n ? m : 2LL * n - 1 - m);
            }
            default:
                return static_cast<int>(((i % n) + n) % n);
        }
    };
    double x = s * im.width - 0.5, y = t * im.height - 0.5;
    double fx = std::floor(x), fy = std::floor(y);
    double ax = x - fx, ay = y - fy;
    long long ix = static_cast<long long>(fx), iy = static_cast<long long>(fy);
    int x0 = index(ix, im.width, wrap_s_), x1 = index(ix + 1, im.width, wrap_s_);
    int y0 = index(iy, im.height, wrap_t_), y1 = index(iy + 1, im.height, wrap_t_);
    if (wrap_s_ == TextureWrap::kOctahedral || wrap_t_ == TextureWrap::kOctahedral) {
        // As pbrt-v4's RemapPixelCoords for the octahedral sphere: across a vertical
        // edge the row mirrors about the middle, across a horizontal one the column.
        // Texel -1 is texel 0's mirror (pbrt-v4 takes texel 1 there, half a texel off
        // the seam: the lookups either side of it would not agree).
        auto texel = [&](long long x, long long y) {
            const long long w = im.width, h = im.height;
            if (x < 0) {
                x = -x - 1, y = h - 1 - y;
            } else if (x >= w) {
                x = 2 * w - 1 - x, y = h - 1 - y;
            }
            if (y < 0) {
                x = w - 1 - x, y = -y - 1;
            } else if (y >= h) {
                x = w - 1 - x, y = 2 * h - 1 - y;
            }
            // Past one texel (a scaled lookup) the remap leaves the image: held there.
            return im.at(static_cast<int>(std::clamp<long long>(x, 0, w - 1)),
                         static_cast<int>(std::clamp<long long>(y, 0, h - 1)));
        };
        return (texel(ix, iy) * (1 - ax) + texel(ix + 1, iy) * ax) * (1 - ay) +
               (texel(ix, iy + 1) * (1 - ax) + texel(ix + 1, iy + 1) * ax) * ay;
    }
    if (wrap_s_ == TextureWrap::kBlack || wrap_t_ == TextureWrap::kBlack) {
        auto texel = [&](int x, int y) { return x < 0 || y < 0 ? Color() : im.at(x, y); };
        return (texel(x0, y0) * (1 - ax) + texel(x1, y0) * ax) * (1 - ay) +
               (texel(x0, y1) * (1 - ax) + texel(x1, y1) * ax) * ay;
    }
    return (im.at(x0, y0) * (1 - ax) + im.at(x1, y0) * ax) * (1 - ay) +
           (im.at(x0, y1) * (1 - ax) + im.at(x1, y1) * ax) * ay;
}

VertexColorTexture::VertexColorTexture(
    std::shared_ptr<const std::vector<std::array<Color, 3>>> c)
    : corners_(std::move(c)) {
    Color sum;
    for (const auto& f : *corners_) sum += (f[0] + f[1] + f[2]) / 3.0;
    if (!corners_->empty()) average_ = sum / double(corners_->size());
}

Color VertexColorTexture::evaluate(const IsectPoint& isect) const {
    if (isect.prim >= corners_->size()) return average_;
    const auto& f = (*corners_)[isect.prim];
    return f[0] * isect.barycentric[0] + f[1] * isect.barycentric[1] +
           f[2] * isect.barycentric[2];
}

TexturePtr uv_image_texture(std::shared_ptr<const Image> image,
                            const std::array<double, 2>& scale,
                            const std::array<double, 2>& offset, TextureWrap wrap) {
    if (scale == std::array<double, 2>{1, 1} && offset == std::array<double, 2>{0, 0} &&
        wrap == TextureWrap::kRepeat)
        return std::make_shared<ImageTexture>(std::move(image));
    // In the (s, t) of MappedImageTexture (t = 1 - v): t' = sv t + 1 - sv - dv.
    return std::make_shared<MappedImageTexture>(
        std::move(image),
        std::array<double, 6>{scale[0], 0, offset[0], 0, scale[1],
                              1 - scale[1] - offset[1]},
        wrap, wrap);
}

Point2 ProjectedTexture::project(const Point3& world) const {
    Point3 p = xf_(world);
    Vector3 d(p.x, p.y, p.z);
    switch (kind_) {
        case Projection::kPlanar:
            return {du_ + dot(d, v1_), dv_ + dot(d, v2_)};
        case Projection::kSpherical: {
            double len = length(d);
            if (!(len > 0)) return {0, 0};
            Vector3 w = d / len;
            double phi = std::atan2(w.y, w.x);
            if (phi < 0) phi += 2 * kPi;
            return {std::acos(std::clamp(w.z, -1.0, 1.0)) / kPi, phi / (2 * kPi)};
        }
        default:
            return {(kPi + std::atan2(p.y, p.x)) / (2 * kPi), p.z};
    }
}

Color ProjectedTexture::evaluate(const IsectPoint& isect) const {
    IsectPoint at = isect;
    at.uv = project(isect.point);
    return inner_->evaluate(at);
}

}  // namespace snell
