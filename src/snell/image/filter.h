// Pixel reconstruction filters, used by filter importance sampling (Ernst et al. 2006;
// pbrt-v4's FilterSampler): a camera sample's position is drawn from the filter's
// (absolute) profile around the pixel centre and carries the weight f / pdf, so every
// sample belongs to exactly one pixel and the film only sums. All filters here are
// separable: f(x, y) = f1(x) f1(y) on [-r, r]^2, r in pixels.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "snell/math/vector.h"
#include "snell/sampling/warp.h"

namespace snell {

struct FilterSample {
    Point2 p;  // position in the pixel's own frame: (0, 0) its upper-left corner, (0.5,
               // 0.5) its centre; outside [0,1)^2 when the filter is wider than a pixel
    double weight;
};

class Filter {
  public:
    virtual ~Filter() = default;
    double radius() const { return radius_; }
    // The profile along one axis, for |x| <= radius.
    virtual double evaluate_1d(double x) const = 0;
    double evaluate(Point2 p) const { return evaluate_1d(p.x) * evaluate_1d(p.y); }
    // A position drawn with density proportional to |f| from u in [0,1)^2.
    virtual FilterSample sample(Point2 u) const;

  protected:
    Filter(double radius);
    void tabulate();  // for sample(): call once the profile is known

    double radius_;
    Distribution1D dist_;
};

// Names of the filters and their default radii.
std::span<const char* const> filter_names();
double default_filter_radius(const std::string& name);
// The named filter of radius `radius` (<= 0: its default), or nullptr for an unknown
// name.
std::unique_ptr<Filter> make_filter(const std::string& name, double radius);

// Uniform over the square: with radius 1/2, exactly the pixel (the default).
class BoxFilter final : public Filter {
  public:
    explicit BoxFilter(double radius) : Filter(radius) {}
    double evaluate_1d(double x) const override { return std::abs(x) <= radius_ ? 1 : 0; }
    FilterSample sample(Point2 u) const override;
};

// The tent 1 - |x| / r.
class TriangleFilter final : public Filter {
  public:
    explicit TriangleFilter(double radius) : Filter(radius) {}
    double evaluate_1d(double x) const override {
        return std::max(0.0, 1 - std::abs(x) / radius_);
    }
    FilterSample sample(Point2 u) const override;
};

// exp(-x^2 / (2 sigma^2)) less its value at the radius (sigma = 0.5 pixel).
class GaussianFilter final : public Filter {
  public:
    GaussianFilter(double radius, double sigma = 0.5);
    double evaluate_1d(double x) const override;

  private:
    double sigma_, edge_;
};

// Mitchell and Netravali 1988 with B = C = 1/3, stretched over the radius (2 by
// default); its negative lobes give samples of negative weight.
class MitchellFilter final : public Filter {
  public:
    explicit MitchellFilter(double radius, double b = 1.0 / 3, double c = 1.0 / 3);
    double evaluate_1d(double x) const override;

  private:
    double b_, c_;
};

// The four-term Blackman-Harris window over [-r, r].
class BlackmanHarrisFilter final : public Filter {
  public:
    explicit BlackmanHarrisFilter(double radius);
    double evaluate_1d(double x) const override;
};

}  // namespace snell
