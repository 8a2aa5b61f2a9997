// Spectral power distributions and reflectances over wavelength (nm): constant,
// tabulated (the CIE illuminants), Planck's blackbody, and the smooth sigmoid-of-a-
// quadratic spectra that RGB values are uplifted to (rgb_to_spectrum.h). Their CIE XYZ
// is the integral against the 1931 observer over 360-830 nm, divided by that of y-bar.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "snell/math/color.h"
#include "snell/spectrum/cie.h"

namespace snell {

// The range snell samples and integrates over (pbrt-v4's and Mitsuba 3's).
constexpr double kLambdaMin = 360, kLambdaMax = 830;

class Spectrum {
  public:
    virtual ~Spectrum() = default;
    virtual double operator()(double nm) const = 0;
};
using SpectrumPtr = std::shared_ptr<const Spectrum>;

class ConstantSpectrum final : public Spectrum {
  public:
    explicit ConstantSpectrum(double v) : v_(v) {}
    double operator()(double) const override { return v_; }

  private:
    double v_;
};

// A CIE table times a scale.
class TabulatedSpectrum final : public Spectrum {
  public:
    TabulatedSpectrum(const SpectralTable& t, double scale) : t_(t), scale_(scale) {}
    double operator()(double nm) const override { return t_(nm) * scale_; }

  private:
    SpectralTable t_;
    double scale_;
};

// Planck's law: spectral radiance of a blackbody at temperature T (kelvin), W/(m^2 sr
// m) at wavelength nm.
double planck(double nm, double kelvin);

// A blackbody's spectrum divided by its value at the peak (Wien's displacement law),
// so that its maximum is 1 (pbrt-v4's BlackbodySpectrum).
class BlackbodySpectrum final : public Spectrum {
  public:
    explicit BlackbodySpectrum(double kelvin);
    double operator()(double nm) const override { return planck(nm, t_) * norm_; }
    double kelvin() const { return t_; }

  private:
    double t_, norm_;
};

// CIE XYZ of a spectrum (1 nm steps), Y of the constant 1 being 1.
Color spectrum_to_xyz(const Spectrum& s);

// A light's spectrum by name: a CIE illuminant ("D65", "A", "F2", ...) or "blackbody
// T" (T in kelvin), divided by its luminance Y so that every named spectrum has Y = 1.
// Null, with the reason in *error, for anything else.
SpectrumPtr named_light_spectrum(const std::string& name, std::string* error);

// CIE illuminant D65 divided by its luminance: the spectrum of RGB white light.
const Spectrum& d65_unit();

// A spectrum given as increasing (nm, value) pairs (held constant beyond the ends), as
// linear sRGB: a reflectance's colour under unit-luminance D65, or an emitter's colour
// (illuminant: its own XYZ). For scenes from other renderers that give spectra.
Color tabulated_spectrum_rgb(const std::vector<double>& nm_value_pairs, bool illuminant);

}  // namespace snell
