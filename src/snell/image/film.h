// The rendered image: linear radiance per pixel, upper-left origin.
#pragma once

#include <vector>

#include "snell/math/color.h"

namespace snell {

struct Film {
    int width = 0, height = 0;
    std::vector<Color> pixels;  // row-major, top row first
    Film() = default;
    Film(int w, int h) : width(w), height(h), pixels(size_t(w) * h) {}
    Color& at(int x, int y) { return pixels[size_t(y) * width + x]; }
    const Color& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

}  // namespace snell
