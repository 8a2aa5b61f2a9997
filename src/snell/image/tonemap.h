// What 8-bit outputs (PNG, PPM) show of the linear radiance: an exposure in stops, then
// a tone curve, then the sRGB encoding. Linear outputs (EXR, PFM) are never touched.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "snell/math/color.h"

namespace snell {

enum class ToneMap {
    kClamp,     // values above 1 clip (the chapter's images, and the default)
    kReinhard,  // L / (1 + L) on luminance, the colour scaled alike (Reinhard et al.
                // 2002)
    kFilmic,    // the ACES filmic curve as fitted by Narkowicz (2015), per channel
};

std::span<const char* const> tonemap_names();  // "clamp", "reinhard", "filmic"
std::optional<ToneMap> tonemap_from_name(const std::string& name);

struct DisplayTransform {
    double exposure = 0;  // stops: radiance times 2^exposure
    ToneMap tonemap = ToneMap::kClamp;
    // The display value in [0, 1] per channel, before the sRGB encoding.
    Color apply(const Color& linear) const;
};

}  // namespace snell
