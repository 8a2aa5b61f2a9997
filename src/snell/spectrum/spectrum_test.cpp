#include "snell/spectrum/spectrum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "snell/spectrum/cie.h"
#include "snell/spectrum/color_space.h"
#include "snell/spectrum/rgb_to_spectrum.h"
#include "snell/spectrum/wavelengths.h"

namespace snell {
namespace {

void expect_color_near(const Color& a, const Color& b, double tol) {
    EXPECT_NEAR(a.r, b.r, tol);
    EXPECT_NEAR(a.g, b.g, tol);
    EXPECT_NEAR(a.b, b.b, tol);
}

TEST(Cie, TablesCoverTheVisibleRange) {
    const CieTables& cie = cie_tables();
    EXPECT_EQ(cie.y.start, 360);
    EXPECT_EQ(cie.y.end, 830);
    EXPECT_EQ(cie.y.bands, 95);
    EXPECT_DOUBLE_EQ(cie.y(555), 1.0);  // y-bar peaks at 555 nm by definition
    EXPECT_NEAR(cie_y_integral(), 106.857, 0.01);
    for (const char* n : {"A", "D50", "D65", "E", "F1", "F2", "F11", "F12"})
        EXPECT_NE(cie_illuminant(n), nullptr) << n;
    EXPECT_EQ(cie_illuminant("D75"), nullptr);
}

// CIE 1931 is normalized so that the equal-energy spectrum has x = y = z.
TEST(Cie, EqualEnergyHasEqualXyz) {
    Color xyz = spectrum_to_xyz(ConstantSpectrum(1));
    expect_color_near(xyz, Color(1), 2e-3);
}

// The film's XYZ-to-sRGB: D65 of luminance 1 is sRGB white; the equal-energy spectrum,
// white-balanced from E to D65 (Bradford), is white too.
TEST(ColorSpace, WhitesMapToWhite) {
    Mat3 to_srgb = xyz_to_rgb(ColorSpace::kSrgb);
    expect_color_near(to_srgb * spectrum_to_xyz(d65_unit()), Color(1), 2e-3);
    Color e = spectrum_to_xyz(ConstantSpectrum(1));
    Mat3 adapt = bradford(e, xy_to_xyz(0.3127, 0.3290));
    expect_color_near(to_srgb * (adapt * e), Color(1), 1e-9);
    for (ColorSpace cs : {ColorSpace::kRec2020, ColorSpace::kAcesCg})
        expect_color_near(srgb_to(cs) * Color(1), Color(1), 1e-9);
}

// IEC 61966-2-1's sRGB-to-XYZ matrix, rounded to four places as the standard prints it.
TEST(ColorSpace, SrgbMatrixMatchesTheStandard) {
    Mat3 m = rgb_to_xyz(ColorSpace::kSrgb);
    const double ref[3][3] = {
        {0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722}, {0.0193, 0.1192, 0.9505}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(m.m[i][j], ref[i][j], 1e-4);
    Mat3 id = m * m.inverse();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(id.m[i][j], i == j ? 1 : 0, 1e-12);
}

// render.color_space: sRGB's primaries in Rec. 2020 (ITU-R BT.2087's matrix) and in
// ACEScg (through Bradford from D65 to the ACES white, as OpenColorIO's configurations
// convert), to the four places those tables print.
TEST(ColorSpace, OutputConversionsMatchPublishedMatrices) {
    std::vector<Color> px = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    std::vector<Color> rec = px, aces = px, same = px;
    convert_pixels(&rec, "rec2020");
    convert_pixels(&aces, "acescg");
    convert_pixels(&same, "srgb");
    const double bt2087[3][3] = {
        {0.6274, 0.3293, 0.0433}, {0.0691, 0.9195, 0.0114}, {0.0164, 0.0880, 0.8956}};
    const double acescg[3][3] = {
        {0.6131, 0.3395, 0.0474}, {0.0702, 0.9164, 0.0134}, {0.0206, 0.1096, 0.8698}};
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(rec[j][i], bt2087[i][j], 2e-4) << i << j;
            EXPECT_NEAR(aces[j][i], acescg[i][j], 2e-3) << i << j;
            EXPECT_EQ(same[j][i], px[j][i]);
        }
}

TEST(Spectrum, BlackbodyPeaksAtWien) {
    for (double t : {3000.0, 5000.0, 6500.0}) {
        BlackbodySpectrum b(t);
        double peak = 2.8977721e6 / t;
        EXPECT_NEAR(b(peak), 1.0, 1e-9);
        EXPECT_LT(b(peak - 20), 1.0);
        EXPECT_LT(b(peak + 20), 1.0);
    }
    // Planck's law at 500 nm and 5000 K: 1.2107e13 W / (m^2 sr m).
    EXPECT_NEAR(planck(500, 5000) / 1.2107e13, 1.0, 1e-3);
}

TEST(Spectrum, NamedLightsHaveUnitLuminance) {
    std::string error;
    for (const char* n : {"D65", "A", "F2", "E", "blackbody 2700", "blackbody 6500"}) {
        SpectrumPtr s = named_light_spectrum(n, &error);
        ASSERT_NE(s, nullptr) << n << ": " << error;
        EXPECT_NEAR(spectrum_to_xyz(*s).g, 1.0, 1e-9) << n;
    }
    EXPECT_EQ(named_light_spectrum("blackbody hot", &error), nullptr);
    EXPECT_NE(error.find("kelvin"), std::string::npos);
    EXPECT_EQ(named_light_spectrum("D75", &error), nullptr);
    EXPECT_NE(error.find("unknown spectrum"), std::string::npos);
    // Illuminant A is a 2856 K blackbody: their chromaticities agree.
    Color a = spectrum_to_xyz(*named_light_spectrum("A", &error));
    Color b = spectrum_to_xyz(*named_light_spectrum("blackbody 2856", &error));
    EXPECT_NEAR(a.r / (a.r + a.g + a.b), b.r / (b.r + b.g + b.b), 1e-3);
    EXPECT_NEAR(a.r / (a.r + a.g + a.b), 0.44757, 1e-3);  // CIE's x of A
}

// The uplift reproduces its RGB: a reflectance's colour under D65, integrated at 1 nm,
// is the RGB it came from, over seeded random colours inside the sRGB cube.
TEST(RgbToSpectrum, ReproducesRgbUnderD65) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const CieTables& cie = cie_tables();
    Mat3 m = xyz_to_rgb(ColorSpace::kSrgb);
    double worst = 0;
    for (int n = 0; n < 300; ++n) {
        Color rgb(u(rng), u(rng), u(rng));
        if (n == 0) rgb = Color(0.5);
        if (n == 1) rgb = Color(0.9, 0.1, 0.1);
        SigmoidPolynomial s = rgb_to_spectrum(rgb);
        Color xyz;
        for (double nm = kLambdaMin; nm <= kLambdaMax; nm += 1) {
            double w = nm == kLambdaMin || nm == kLambdaMax ? 0.5 : 1;
            xyz += Color(cie.x(nm), cie.y(nm), cie.z(nm)) * (s(nm) * d65_unit()(nm) * w);
        }
        Color back = m * (xyz / cie_y_integral());
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(back[c], rgb[c], 0.01) << rgb.r << " " << rgb.g << " " << rgb.b;
            worst = std::max(worst, std::abs(back[c] - rgb[c]));
        }
        for (double nm = kLambdaMin; nm <= kLambdaMax; nm += 10) {
            EXPECT_GE(s(nm), 0.0);  // a reflectance: in [0, 1] everywhere
            EXPECT_LE(s(nm), 1.0);
        }
    }
    RecordProperty("worst_rgb_error", std::to_string(worst));
    // Broken values (a NaN or infinite texel) give a spectrum, not undefined behaviour.
    const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
    for (Color c : {Color(nan, 0.5, 0.5), Color(inf, 0.2, 0.1), Color(-1, nan, 2)})
        EXPECT_TRUE(std::isfinite(rgb_to_spectrum(c)(550)));
    EXPECT_EQ(rgb_unbounded(Color(inf, 1, 1)).scale, 0.0);
    EXPECT_EQ(rgb_to_spectrum(Color(1))(500), 1.0);
    EXPECT_EQ(rgb_to_spectrum(Color(0))(500), 0.0);
}

TEST(Wavelengths, VisiblePdfIsADensityAndItsSampleInvertsTheCdf) {
    double sum = 0, cdf = 0;
    for (double nm = kLambdaMin; nm < kLambdaMax; nm += 0.01)
        sum += visible_wavelength_pdf(nm + 0.005) * 0.01;
    EXPECT_NEAR(sum, 1.0, 1e-4);
    double nm = kLambdaMin;
    for (double u : {0.1, 0.25, 0.5, 0.75, 0.9}) {
        double target = sample_visible_wavelength(u);
        for (; nm < target; nm += 0.01) cdf += visible_wavelength_pdf(nm + 0.005) * 0.01;
        EXPECT_NEAR(cdf, u, 2e-4);
    }
}

TEST(Wavelengths, HeroRotationAndTermination) {
    SampledWavelengths w = SampledWavelengths::sample_visible(0.3);
    for (int i = 0; i < kSpectrumSamples; ++i) {
        EXPECT_GE(w[i], kLambdaMin);
        EXPECT_LE(w[i], kLambdaMax);
        EXPECT_GT(w.pdf(i), 0);
    }
    EXPECT_DOUBLE_EQ(w[1], sample_visible_wavelength(0.3 + 1.0 / 3));
    double p0 = w.pdf(0);
    w.terminate_secondary();
    EXPECT_TRUE(w.secondary_terminated());
    EXPECT_DOUBLE_EQ(w.pdf(0), p0 / kSpectrumSamples);
    EXPECT_EQ(w.pdf(1), 0);
}

// The film's estimate is unbiased: D65 light seen directly averages to sRGB white, and
// a reflectance uplifted from RGB under it to that RGB, for hero wavelengths and for
// terminated (hero-only) paths.
TEST(Wavelengths, EstimatorConvergesToTheRgb) {
    for (bool terminate : {false, true}) {
        Color white, red;
        const int n = 20000;
        Color rgb(0.7, 0.2, 0.1);
        for (int k = 0; k < n; ++k) {
            SampledWavelengths w = SampledWavelengths::sample_visible((k + 0.5) / n);
            if (terminate) w.terminate_secondary();
            white += w.to_rgb(w.d65());
            red += w.to_rgb(w.albedo(rgb) * w.d65());
        }
        expect_color_near(white / n, Color(1), 4e-3);
        expect_color_near(red / n, rgb, 0.01);
    }
}

}  // namespace
}  // namespace snell
