// Measured BRDFs in the format of the RGL material database (Dupuy and Jakob 2018, "An
// Adaptive Parameterization for Efficient Material Acquisition and Rendering"): a
// tensor file of tables over the microfacet normal's unit square, conditioned on the
// outgoing direction. pbrt-v4's `measured` material and Mitsuba 3's `measured` BSDF read
// the same files; so does snell's `measured` material.
//
// The model: f(wo, wi) = R(u) D(wm) / (4 sigma(wo) cos theta_i), with wm the half vector,
// D the tabulated normal distribution, sigma the projected area of the microfacets
// seen from wo, and R the measured reflectance (per wavelength) at the point u of the
// visible-normal warp's sample space that maps to wm. Sampling draws u from the
// luminance table, warps it through the visible normals to wm, and reflects wo.
//
// Directions are in the shading frame (z up), as for every lobe; the BRDF is two-sided.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "snell/math/color.h"
#include "snell/math/vector.h"
#include "snell/sampling/tabulated_2d.h"

namespace snell {

struct BsdfSample;

// One field of a tensor file: its type code (the format's: 1 uint8, 2 int8, ... 9
// float16, 10 float32, 11 float64), shape, and bytes.
struct TensorField {
    uint8_t dtype = 0;
    std::vector<uint64_t> shape;
    std::vector<uint8_t> data;
};
using TensorFields = std::vector<std::pair<std::string, TensorField>>;

// Reads a tensor file ("tensor_file\0", version 1.0, then each field's name, rank,
// type, offset and shape); throws InputError "path: error: ..." for anything malformed
// (and for sizes beyond the memory limit).
TensorFields read_tensor_file(const std::string& path);
// Writes one (for tests and tools); returns false when the file cannot be written.
bool write_tensor_file(const std::string& path, const TensorFields& fields);

class MeasuredBrdf {
  public:
    // Loads an RGL .bsdf file; throws InputError naming the file.
    static std::shared_ptr<const MeasuredBrdf> load(const std::string& path);

    // lambda: the three wavelengths (nm) of a spectral path, or null for RGB (the
    // measured spectra's linear sRGB under D65, computed once at load).
    Color f(Vector3 wo, Vector3 wi, const double* lambda) const;
    std::optional<BsdfSample> sample(Vector3 wo, Point2 u, const double* lambda) const;
    double pdf(Vector3 wo, Vector3 wi) const;
    // The RGB directional albedo seen from the normal (for the BSDF's lobe weights and
    // the chapter's reading).
    const Color& albedo() const { return albedo_; }
    bool isotropic() const { return isotropic_; }
    const std::string& description() const { return description_; }

  private:
    MeasuredBrdf() = default;
    Color reflectance(Point2 u, double phi_o, double theta_o, const double* lambda) const;

    Tabulated2D ndf_, sigma_, vndf_, luminance_, spectra_, rgb_;
    bool isotropic_ = true;
    Color albedo_;
    std::string description_;
};

}  // namespace snell
