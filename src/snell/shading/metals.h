// The named metals of the scene format (Au, Ag, Cu, Al, Cr): measured eta and k.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "snell/math/color.h"

namespace snell {

struct MetalIndex {
    double eta, k;
};
struct MetalRgb {
    Color eta, k;
};

std::vector<std::string> metal_names();
// eta and k at a wavelength in nm (linear interpolation of the measurements).
std::optional<MetalIndex> metal_spectral(const std::string& name, double lambda_nm);
// Per RGB channel: eta and k averaged over the wavelengths that channel sees.
std::optional<MetalRgb> metal_rgb(const std::string& name);

}  // namespace snell
