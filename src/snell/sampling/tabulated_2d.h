// A piecewise-bilinear function on the unit square, tabulated at the nodes of a regular
// grid, and optionally conditioned on up to three parameters (each tabulated at its own
// sorted values; between them the tables are blended linearly). As a distribution it is
// sampled by inverting its marginal CDF in y and then its conditional CDF in x, each of
// which is piecewise quadratic; `invert` maps a point back to the uniform sample that
// gives it. This is the warp of Dupuy and Jakob's measured BRDFs (2018), which Mitsuba
// and pbrt-v4 call Marginal2D and PiecewiseLinear2D; the measured material's
// tables (its visible-normal distribution, its luminance and spectra) are of this kind.
//
// Layout of `values`: the parameters' slices, the first parameter outermost, each slice
// rows of y (size_y of them) of size_x values in x. Node (i, j) lies at
// (i / (size_x - 1), j / (size_y - 1)).
#pragma once

#include <cstdint>
#include <vector>

#include "snell/math/vector.h"

namespace snell {

class Tabulated2D {
  public:
    static constexpr int kMaxParams = 3;

    struct Result {
        Point2 p;
        double pdf = 0;   // density over the unit square (raw value unless normalized)
        bool ok = false;  // false: the table has no mass there (p means nothing)
    };

    Tabulated2D() = default;
    // params[d]: parameter d's sorted values (a size of 1 is a constant). As a
    // distribution (`distribution` true) each slice is scaled to integrate to 1 and
    // its CDFs are built; else the values are kept as given, for `eval` alone.
    // Sizes must be at least 2 in x and y, and values.size() their product with the
    // parameters' sizes (the caller checks a file's shapes before).
    Tabulated2D(std::vector<float> values, int size_x, int size_y,
                std::vector<std::vector<float>> params, bool distribution);

    // The value at p (clamped into the square), the parameters blended.
    double eval(Point2 p, const double* params = nullptr) const;
    // A point distributed by the table (density `pdf` over the unit square) from a
    // uniform u. Only for a distribution.
    Result sample(Point2 u, const double* params = nullptr) const;
    // The u that sample() maps to p, and the density at p. Only for a distribution.
    Result invert(Point2 p, const double* params = nullptr) const;

    int size_x() const { return nx_; }
    int size_y() const { return ny_; }
    size_t bytes() const;

  private:
    // The slices a parameter point blends: up to 2^kMaxParams offsets and weights.
    struct Blend {
        int count = 1;
        uint32_t slice[1 << kMaxParams] = {0};
        double weight[1 << kMaxParams] = {1};
    };
    Blend blend(const double* params) const;
    // table[slice * stride + index], blended.
    static double lookup(const std::vector<float>& table, size_t stride, size_t index,
                         const Blend& b);

    int nx_ = 0, ny_ = 0;
    std::vector<std::vector<float>> params_;
    std::vector<float> data_;         // each slice normalized when a distribution
    std::vector<float> marginal_;     // per slice, size_y: the marginal CDF in y
    std::vector<float> conditional_;  // per slice, size_x * size_y: each row's CDF in x
};

}  // namespace snell
