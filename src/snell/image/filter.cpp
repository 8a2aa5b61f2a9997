#include "snell/image/filter.h"

#include <cmath>
#include <vector>

namespace snell {
namespace {

constexpr const char* kNames[] = {"box", "triangle", "gaussian", "mitchell",
                                  "blackman_harris"};
// Table entries per unit of radius for the tabulated filters (pbrt-v4 uses 32).
constexpr int kTablePerUnit = 64;

}  // namespace

std::span<const char* const> filter_names() { return kNames; }

double default_filter_radius(const std::string& name) {
    if (name == "box") return 0.5;
    if (name == "triangle") return 1;
    if (name == "gaussian") return 1.5;
    return 2;  // mitchell, blackman_harris
}

std::unique_ptr<Filter> make_filter(const std::string& name, double radius) {
    if (radius <= 0) radius = default_filter_radius(name);
    if (name == "box") return std::make_unique<BoxFilter>(radius);
    if (name == "triangle") return std::make_unique<TriangleFilter>(radius);
    if (name == "gaussian") return std::make_unique<GaussianFilter>(radius);
    if (name == "mitchell") return std::make_unique<MitchellFilter>(radius);
    if (name == "blackman_harris") return std::make_unique<BlackmanHarrisFilter>(radius);
    return nullptr;
}

Filter::Filter(double radius) : radius_(radius) {}

void Filter::tabulate() {
    int n = std::max(8, static_cast<int>(std::ceil(2 * radius_ * kTablePerUnit)));
    std::vector<Real> f(n);
    for (int i = 0; i < n; ++i)
        f[i] = evaluate_1d(-radius_ + (i + 0.5) * 2 * radius_ / n);
    dist_ = Distribution1D(f, -radius_, radius_);
}

FilterSample Filter::sample(Point2 u) const {
    // Each axis from its tabulated |f1|; the weight f / pdf corrects the tabulation and
    // carries the sign of the negative lobes.
    double px, py;
    double x = dist_.sample(u.x, &px), y = dist_.sample(u.y, &py);
    double w = evaluate_1d(x) * evaluate_1d(y) / (px * py);
    return {{0.5 + x, 0.5 + y}, w};
}

FilterSample BoxFilter::sample(Point2 u) const {
    // Radius 1/2: the sample is the pixel position itself, untouched by any arithmetic.
    if (radius_ == 0.5) return {u, 1};
    return {{0.5 + (2 * u.x - 1) * radius_, 0.5 + (2 * u.y - 1) * radius_}, 1};
}

FilterSample TriangleFilter::sample(Point2 u) const {
    return {{0.5 + sample_tent(u.x, radius_), 0.5 + sample_tent(u.y, radius_)}, 1};
}

GaussianFilter::GaussianFilter(double radius, double sigma)
    : Filter(radius),
      sigma_(sigma),
      edge_(std::exp(-radius * radius / (2 * sigma * sigma))) {
    tabulate();
}

double GaussianFilter::evaluate_1d(double x) const {
    return std::max(0.0, std::exp(-x * x / (2 * sigma_ * sigma_)) - edge_);
}

MitchellFilter::MitchellFilter(double radius, double b, double c)
    : Filter(radius), b_(b), c_(c) {
    tabulate();
}

double MitchellFilter::evaluate_1d(double x) const {
    x = std::abs(2 * x / radius_);  // the kernel's own support is [-2, 2]
    double b = b_, c = c_;
    if (x > 2) return 0;
    if (x > 1)
        return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x +
                (-12 * b - 48 * c) * x + (8 * b + 24 * c)) /
               6;
    return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x +
            (6 - 2 * b)) /
           6;
}

BlackmanHarrisFilter::BlackmanHarrisFilter(double radius) : Filter(radius) { tabulate(); }

double BlackmanHarrisFilter::evaluate_1d(double x) const {
    if (std::abs(x) > radius_) return 0;
    double t = (x / radius_ + 1) / 2;  // in [0, 1]
    constexpr double a0 = 0.35875, a1 = 0.48829, a2 = 0.14128, a3 = 0.01168;
    return a0 - a1 * std::cos(2 * kPi * t) + a2 * std::cos(4 * kPi * t) -
           a3 * std::cos(6 * kPi * t);
}

}  // namespace snell
