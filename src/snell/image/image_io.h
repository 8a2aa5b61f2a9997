// Image files: PNG (8-bit sRGB), EXR and PFM (linear float), PPM (8-bit sRGB) out;
// PNG, JPEG, HDR and EXR in, for textures and reference images.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "snell/image/image.h"
#include "snell/image/tonemap.h"

namespace snell {

struct ImageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The format an output path's extension names ("png", "exr", "pfm", "ppm"), or "" if
// none.
std::string image_format_for(const std::string& path);

// Writes `image` to `path` through a temporary file in the same folder, renamed over
// `path` only once complete: a failure never leaves a partial or truncated file. Extra
// layers (AOVs) go into the same EXR, or beside a PFM as NAME.layer.pfm; other formats
// do not take them. 8-bit formats show the image through `display` (exposure, tone
// curve); EXR and PFM hold the radiance exactly. Throws ImageError.
void write_image(const Image& image, const std::string& path,
                 const std::vector<ImageLayer>& layers = {},
                 const DisplayTransform& display = {});

// Removes the temporary file an interrupted write_image leaves: for a SIGINT or SIGTERM
// handler (async-signal-safe: one unlink of a path stored before the write began).
void remove_partial_output() noexcept;

// Marks `path` as the file being written until destroyed (write_image uses it; public
// for tests of the handler).
class PartialOutput {
  public:
    explicit PartialOutput(const std::string& path);
    ~PartialOutput();
    PartialOutput(const PartialOutput&) = delete;
    PartialOutput& operator=(const PartialOutput&) = delete;
};

// Reads an image as linear RGB (8-bit files are decoded from sRGB unless `srgb` is
// false: normal maps hold plain numbers). Throws ImageError.
Image read_image(const std::string& path, bool srgb = true);

// An encoded PNG or JPEG image held in memory (a glTF buffer's); `name` appears in
// messages. Throws ImageError.
Image decode_image(const std::vector<unsigned char>& bytes, const std::string& name,
                   bool srgb = true);

// The alpha channel of an encoded PNG (opaque where it has none, and for a JPEG), as
// plain numbers in every channel (alpha is linear). Throws ImageError.
Image decode_alpha(const std::vector<unsigned char>& bytes, const std::string& name);

// The channel names of an EXR file ("R", "G", "B", "albedo.R", ...). Throws ImageError.
std::vector<std::string> exr_channels(const std::string& path);
// One layer of an EXR (its channels "layer.X" in the order given, up to three; missing
// ones read as 0). Throws ImageError.
Image read_exr_layer(const std::string& path, const std::string& layer,
                     const std::vector<std::string>& channels);

// sRGB transfer functions (IEC 61966-2-1).
double srgb_encode(double linear);
double srgb_decode(double encoded);
// The 8-bit sRGB code of a linear value, clamped to [0, 1], rounded to nearest.
unsigned char to_srgb8(double linear);

}  // namespace snell
