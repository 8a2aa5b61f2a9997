// Hero-wavelength spectral sampling (Wilkie et al. 2014; pbrt-v4's SampledWavelengths):
// a path carries radiance at a few wavelengths at once, the first (the hero) drawn
// from a density that follows the eye's sensitivity and the others rotated from it by
// equal fractions of that density's range, so that together they stratify it. snell's
// transport carries them in the channels of Color: in spectral mode a Color holds the
// path's values at its wavelengths, not RGB. A dispersive refraction keeps the hero
// alone (terminate_secondary()). The film receives their CIE XYZ estimate in linear
// sRGB.
#pragma once

#include "snell/math/color.h"
#include "snell/spectrum/rgb_to_spectrum.h"
#include "snell/spectrum/spectrum.h"

namespace snell {

// Wavelengths per path: the channels of a Color.
constexpr int kSpectrumSamples = 3;

// pbrt-v4's visible-wavelength density, proportional to 1 / cosh^2(0.0072 (nm - 538))
// over 360-830 nm, and its inverse-CDF sample.
double visible_wavelength_pdf(double nm);
double sample_visible_wavelength(double u);

class SampledWavelengths {
  public:
    static SampledWavelengths sample_visible(double u);
    static SampledWavelengths uniform(double u);  // for tests: a constant density

    double operator[](int i) const { return lambda_[i]; }
    double pdf(int i) const { return pdf_[i]; }
    void terminate_secondary();
    bool secondary_terminated() const;

    // A spectrum, a reflectance uplifted from RGB, or an RGB value that is not bounded
    // by 1 (an index, k, an absorption), at the wavelengths.
    Color sample(const Spectrum& s) const;
    Color albedo(const Color& rgb) const;
    Color unbounded(const Color& rgb) const;
    // Emitted radiance given as RGB: its unbounded spectrum times unit-luminance D65
    // (RGB white light is D65).
    Color illuminant(const Color& rgb) const;
    // The unit-luminance D65 at the wavelengths.
    const Color& d65() const { return d65_; }

    // The path's values at the wavelengths as CIE XYZ (the Monte Carlo estimate of the
    // integrals against the colour-matching functions), and as linear sRGB.
    Color to_xyz(const Color& values) const;
    Color to_rgb(const Color& values) const;

  private:
    double lambda_[kSpectrumSamples], pdf_[kSpectrumSamples];
    Color d65_;
    void finish();
};

}  // namespace snell
