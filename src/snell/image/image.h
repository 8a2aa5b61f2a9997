// A linear-RGB raster: rendered images, textures, reference images. Row-major, top row
// first, upper-left origin.
#pragma once

#include <string>
#include <vector>

#include "snell/math/color.h"

namespace snell {

struct Image {
    int width = 0, height = 0;
    std::vector<Color> pixels;
    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(size_t(w) * h) {}
    Color& at(int x, int y) { return pixels[size_t(y) * width + x]; }
    const Color& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

// An extra image written beside the main one (an arbitrary output variable): `channels`
// names its 1 to 3 channels ("R", "G", "B" or "X", "Y", "Z" or "Z" alone); an EXR stores
// it as the layer `name`, a PFM as the file NAME.name.pfm beside the main one.
struct ImageLayer {
    std::string name;
    std::vector<std::string> channels;
    Image image;  // only the first channels.size() components are used
};

}  // namespace snell
