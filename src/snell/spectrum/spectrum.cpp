#include "snell/spectrum/spectrum.h"

#include <charconv>
#include <cmath>

#include "snell/spectrum/color_space.h"

namespace snell {

double planck(double nm, double kelvin) {
    if (kelvin <= 0) return 0;
    constexpr double c = 299792458.0, h = 6.62606957e-34, kb = 1.3806488e-23;
    double l = nm * 1e-9;
    return (2 * h * c * c) /
           (std::pow(l, 5) * (std::exp((h * c) / (l * kb * kelvin)) - 1));
}

BlackbodySpectrum::BlackbodySpectrum(double kelvin) : t_(kelvin) {
    double peak_nm = 2.8977721e-3 / kelvin * 1e9;  // Wien's displacement constant
    norm_ = 1 / planck(peak_nm, kelvin);
}

Color spectrum_to_xyz(const Spectrum& s) {
    const CieTables& cie = cie_tables();
    Color xyz;
    for (double nm = kLambdaMin; nm <= kLambdaMax; nm += 1) {
        double v = s(nm) * (nm == kLambdaMin || nm == kLambdaMax ? 0.5 : 1.0);
        xyz += Color(cie.x(nm), cie.y(nm), cie.z(nm)) * v;
    }
    return xyz / cie_y_integral();
}

namespace {
SpectrumPtr unit_luminance(std::shared_ptr<Spectrum> s, const SpectralTable* t,
                           double kelvin) {
    double y = spectrum_to_xyz(*s).g;
    if (t) return std::make_shared<TabulatedSpectrum>(*t, 1 / y);
    class Scaled final : public Spectrum {
      public:
        Scaled(double k, double scale) : b_(k), scale_(scale) {}
        double operator()(double nm) const override { return b_(nm) * scale_; }

      private:
        BlackbodySpectrum b_;
        double scale_;
    };
    return std::make_shared<Scaled>(kelvin, 1 / y);
}
}  // namespace

SpectrumPtr named_light_spectrum(const std::string& name, std::string* error) {
    if (const SpectralTable* t = cie_illuminant(name))
        return unit_luminance(std::make_shared<TabulatedSpectrum>(*t, 1), t, 0);
    constexpr std::string_view kBlackbody = "blackbody ";
    if (name.starts_with(kBlackbody)) {
        double k = 0;
        const char* b = name.data() + kBlackbody.size();
        const char* e = name.data() + name.size();
        auto [p, ec] = std::from_chars(b, e, k);
        if (ec == std::errc() && p == e && k >= 100 && k <= 1e6)
            return unit_luminance(std::make_shared<BlackbodySpectrum>(k), nullptr, k);
        *error =
            "a blackbody's temperature must be a number of kelvin in [100, 1e6], "
            "not '" +
            std::string(b, e) + "'";
        return nullptr;
    }
    std::string names;
    for (const auto& [n, t] : cie_tables().illuminants) names += n + ", ";
    *error = "unknown spectrum '" + name + "' (expected one of " + names +
             "or 'blackbody T' with T in kelvin)";
    return nullptr;
}

const Spectrum& d65_unit() {
    static const SpectrumPtr s = [] {
        std::string error;
        return named_light_spectrum("D65", &error);
    }();
    return *s;
}

Color tabulated_spectrum_rgb(const std::vector<double>& p, bool illuminant) {
    class Table final : public Spectrum {
      public:
        explicit Table(const std::vector<double>& pairs) : p_(pairs) {}
        double operator()(double nm) const override {
            size_t n = p_.size() / 2;
            if (n == 0) return 0;
            if (nm <= p_[0]) return p_[1];
            if (nm >= p_[2 * (n - 1)]) return p_[2 * n - 1];
            size_t i = 0;
            while (i + 2 < n && nm > p_[2 * (i + 1)]) ++i;
            double f = (nm - p_[2 * i]) / (p_[2 * (i + 1)] - p_[2 * i]);
            return p_[2 * i + 1] * (1 - f) + p_[2 * i + 3] * f;
        }

      private:
        const std::vector<double>& p_;
    };
    class Lit final : public Spectrum {
      public:
        explicit Lit(const Spectrum& s) : s_(s) {}
        double operator()(double nm) const override { return s_(nm) * d65_unit()(nm); }

      private:
        const Spectrum& s_;
    };
    Table t(p);
    Mat3 m = xyz_to_rgb(ColorSpace::kSrgb);
    return illuminant ? m * spectrum_to_xyz(t) : m * spectrum_to_xyz(Lit(t));
}

}  // namespace snell
