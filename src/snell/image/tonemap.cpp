#include "snell/image/tonemap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace snell {
namespace {

constexpr std::array<const char*, 3> kNames = {"clamp", "reinhard", "filmic"};

double clamp01(double v) { return std::isnan(v) ? 0 : std::clamp(v, 0.0, 1.0); }

// Narkowicz's fit of the ACES reference rendering and output transforms (sRGB, 1000
// nits scaled to [0, 1]): (x (a x + b)) / (x (c x + d) + e).
double aces_fitted(double x) {
    x = std::max(x, 0.0);
    return clamp01((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14));
}

}  // namespace

std::span<const char* const> tonemap_names() { return kNames; }

std::optional<ToneMap> tonemap_from_name(const std::string& name) {
    if (name == "clamp") return ToneMap::kClamp;
    if (name == "reinhard") return ToneMap::kReinhard;
    if (name == "filmic") return ToneMap::kFilmic;
    return std::nullopt;
}

Color DisplayTransform::apply(const Color& linear) const {
    Color c = exposure == 0 ? linear : linear * std::exp2(exposure);
    switch (tonemap) {
        case ToneMap::kClamp:
            return {clamp01(c.r), clamp01(c.g), clamp01(c.b)};
        case ToneMap::kReinhard: {
            double l = c.luminance();
            if (!(l > 0)) return {0, 0, 0};
            double scale = (l / (1 + l)) / l;
            return {clamp01(c.r * scale), clamp01(c.g * scale), clamp01(c.b * scale)};
        }
        case ToneMap::kFilmic:
            return {aces_fitted(c.r), aces_fitted(c.g), aces_fitted(c.b)};
    }
    return {clamp01(c.r), clamp01(c.g), clamp01(c.b)};
}

}  // namespace snell
