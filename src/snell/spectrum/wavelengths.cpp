#include "snell/spectrum/wavelengths.h"

#include <algorithm>
#include <cmath>

#include "snell/spectrum/color_space.h"

namespace snell {

double visible_wavelength_pdf(double nm) {
    if (nm < kLambdaMin || nm > kLambdaMax) return 0;
    double c = std::cosh(0.0072 * (nm - 538));
    return 0.0039398042 / (c * c);
}

double sample_visible_wavelength(double u) {
    return 538 - 138.888889 * std::atanh(0.85691062 - 1.82750197 * u);
}

SampledWavelengths SampledWavelengths::sample_visible(double u) {
    SampledWavelengths w;
    for (int i = 0; i < kSpectrumSamples; ++i) {
        double up = u + static_cast<double>(i) / kSpectrumSamples;
        if (up >= 1) up -= 1;
        w.lambda_[i] = std::clamp(sample_visible_wavelength(up), kLambdaMin, kLambdaMax);
        w.pdf_[i] = visible_wavelength_pdf(w.lambda_[i]);
    }
    w.finish();
    return w;
}

SampledWavelengths SampledWavelengths::uniform(double u) {
    SampledWavelengths w;
    double width = kLambdaMax - kLambdaMin;
    for (int i = 0; i < kSpectrumSamples; ++i) {
        double up = u + static_cast<double>(i) / kSpectrumSamples;
        if (up >= 1) up -= 1;
        w.lambda_[i] = kLambdaMin + up * width;
        w.pdf_[i] = 1 / width;
    }
    w.finish();
    return w;
}

void SampledWavelengths::finish() {
    const Spectrum& d65 = d65_unit();
    for (int i = 0; i < kSpectrumSamples; ++i) d65_[i] = d65(lambda_[i]);
}

void SampledWavelengths::terminate_secondary() {
    if (secondary_terminated()) return;
    for (int i = 1; i < kSpectrumSamples; ++i) pdf_[i] = 0;
    pdf_[0] /= kSpectrumSamples;
}

bool SampledWavelengths::secondary_terminated() const {
    for (int i = 1; i < kSpectrumSamples; ++i)
        if (pdf_[i] != 0) return false;
    return true;
}

Color SampledWavelengths::sample(const Spectrum& s) const {
    Color c;
    for (int i = 0; i < kSpectrumSamples; ++i) c[i] = s(lambda_[i]);
    return c;
}

Color SampledWavelengths::albedo(const Color& rgb) const {
    SigmoidPolynomial s = rgb_to_spectrum(rgb);
    Color c;
    for (int i = 0; i < kSpectrumSamples; ++i) c[i] = s(lambda_[i]);
    return c;
}

Color SampledWavelengths::unbounded(const Color& rgb) const {
    RgbSpectrum s = rgb_unbounded(rgb);
    Color c;
    if (s.scale == 0) return c;
    for (int i = 0; i < kSpectrumSamples; ++i) c[i] = s(lambda_[i]);
    return c;
}

Color SampledWavelengths::illuminant(const Color& rgb) const {
    return unbounded(rgb) * d65_;
}

Color SampledWavelengths::to_xyz(const Color& v) const {
    const CieTables& cie = cie_tables();
    Color xyz;
    for (int i = 0; i < kSpectrumSamples; ++i) {
        if (pdf_[i] == 0) continue;
        double l = lambda_[i], w = v[i] / pdf_[i];
        xyz += Color(cie.x(l), cie.y(l), cie.z(l)) * w;
    }
    return xyz / (kSpectrumSamples * cie_y_integral());
}

Color SampledWavelengths::to_rgb(const Color& v) const {
    static const Mat3 m = xyz_to_rgb(ColorSpace::kSrgb);
    return m * to_xyz(v);
}

}  // namespace snell
