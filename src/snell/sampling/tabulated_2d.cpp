#include "snell/sampling/tabulated_2d.h"

#include <algorithm>
#include <cmath>

namespace snell {

namespace {

// The largest i in [0, n - 2] with below(i) true (0 when none is): the interval of a
// monotone table that holds a value.
template <typename Below>
int find_interval(int n, const Below& below) {
    int lo = 0, hi = n - 2;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (below(mid))
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

// A coordinate held in [0, 1], NaN taken as 0 (std::clamp would keep it).
double unit(double v) { return v >= 0 ? (v <= 1 ? v : 1) : 0; }

// The fraction t in [0, 1] of a unit interval over which a density rising linearly from
// a to b accumulates r: a t + (b - a) t^2 / 2 = r.
double solve_linear(double a, double b, double r) {
    double t;
    if (std::abs(a - b) < 1e-4 * (a + b))
        t = 2 * r / (a + b);
    else
        t = (a - std::sqrt(std::max(0.0, a * a - 2 * r * (a - b)))) / (a - b);
    return unit(t);
}

}  // namespace

Tabulated2D::Tabulated2D(std::vector<float> values, int size_x, int size_y,
                         std::vector<std::vector<float>> params, bool distribution)
    : nx_(size_x), ny_(size_y), params_(std::move(params)), data_(std::move(values)) {
    size_t slices = 1;
    for (const auto& p : params_) slices *= p.size();
    const size_t n = size_t(nx_) * ny_;
    if (!distribution) return;
    marginal_.assign(slices * ny_, 0.0f);
    conditional_.assign(slices * n, 0.0f);
    std::vector<double> cond(n), marg(ny_);
    for (size_t s = 0; s < slices; ++s) {
        float* v = data_.data() + s * n;
        // Each row's CDF in x, then the rows' totals' CDF in y (cells of unit width), in
        // double: float sums of large values would overflow before the normalization.
        for (int y = 0; y < ny_; ++y) {
            double sum = 0;
            const float* row = v + size_t(y) * nx_;
            cond[size_t(y) * nx_] = 0;
            for (int x = 0; x + 1 < nx_; ++x) {
                sum += 0.5 * (double(row[x]) + double(row[x + 1]));
                cond[size_t(y) * nx_ + x + 1] = sum;
            }
        }
        double sum = 0;
        marg[0] = 0;
        for (int y = 0; y + 1 < ny_; ++y) {
            sum += 0.5 * (cond[size_t(y + 1) * nx_ - 1] + cond[size_t(y + 2) * nx_ - 1]);
            marg[y + 1] = sum;
        }
        // A slice of no mass (or of values whose sum is not finite) is zero: sampling it
        // fails (pdf 0) rather than divide.
        if (!(sum > 0) || !std::isfinite(sum)) {
            std::fill(v, v + n, 0.0f);
            continue;
        }
        double scale = 1 / sum;
        for (size_t i = 0; i < n; ++i) {
            v[i] = float(v[i] * scale);
            conditional_[s * n + i] = float(cond[i] * scale);
        }
        for (int y = 0; y < ny_; ++y) marginal_[s * ny_ + y] = float(marg[y] * scale);
    }
}

size_t Tabulated2D::bytes() const {
    size_t b = sizeof(float) * (data_.size() + marginal_.size() + conditional_.size());
    for (const auto& p : params_) b += sizeof(float) * p.size();
    return b;
}

Tabulated2D::Blend Tabulated2D::blend(const double* params) const {
    Blend b;
    size_t stride = 1;
    // The last parameter varies fastest.
    for (int d = int(params_.size()) - 1; d >= 0; --d) {
        const std::vector<float>& vals = params_[d];
        int n = int(vals.size());
        if (n > 1) {
            double x = params[d];
            int i = find_interval(n, [&](int k) { return vals[k] <= x; });
            double w1 =
                std::clamp((x - vals[i]) / (double(vals[i + 1]) - vals[i]), 0.0, 1.0);
            if (!(w1 == w1)) w1 = 0;  // a NaN parameter: the first slice
            int count = b.count;
            for (int k = 0; k < count; ++k) {
                b.slice[count + k] = b.slice[k] + uint32_t((i + 1) * stride);
                b.weight[count + k] = b.weight[k] * w1;
                b.slice[k] += uint32_t(i * stride);
                b.weight[k] *= 1 - w1;
            }
            b.count = 2 * count;
        }
        stride *= size_t(n);
    }
    return b;
}

double Tabulated2D::lookup(const std::vector<float>& table, size_t stride, size_t index,
                           const Blend& b) {
    double v = 0;
    for (int k = 0; k < b.count; ++k)
        if (b.weight[k] != 0) v += b.weight[k] * table[b.slice[k] * stride + index];
    return v;
}

double Tabulated2D::eval(Point2 p, const double* params) const {
    Blend b = blend(params);
    double x = unit(p.x) * (nx_ - 1), y = unit(p.y) * (ny_ - 1);
    int i = std::min(int(x), nx_ - 2), j = std::min(int(y), ny_ - 2);
    double s = x - i, t = y - j;
    const size_t n = size_t(nx_) * ny_, at = size_t(j) * nx_ + i;
    double v00 = lookup(data_, n, at, b), v10 = lookup(data_, n, at + 1, b),
           v01 = lookup(data_, n, at + nx_, b), v11 = lookup(data_, n, at + nx_ + 1, b);
    double v = (1 - t) * ((1 - s) * v00 + s * v10) + t * ((1 - s) * v01 + s * v11);
    return marginal_.empty() ? v : v * (nx_ - 1) * (ny_ - 1);
}

Tabulated2D::Result Tabulated2D::sample(Point2 u, const double* params) const {
    Blend b = blend(params);
    const size_t n = size_t(nx_) * ny_;
    auto marginal = [&](int j) { return lookup(marginal_, ny_, j, b); };
    double total = marginal(ny_ - 1);
    if (!(total > 0)) return {};
    // The row: the marginal CDF's interval, then the fraction within it.
    // Samples kept off the square's edges, as pbrt-v4 does: an edge row or column of no
    // mass is then passed over rather than chosen.
    const double lo = 0x1p-24, hi = 1 - 0x1p-24;
    u = {std::clamp(unit(u.x), lo, hi), std::clamp(unit(u.y), lo, hi)};
    double target = u.y * total;
    int j = find_interval(ny_, [&](int k) { return marginal(k) < target; });
    size_t row = size_t(j) * nx_;
    double r0 = lookup(conditional_, n, row + nx_ - 1, b),
           r1 = lookup(conditional_, n, row + 2 * nx_ - 1, b);
    if (!(r0 + r1 > 0)) return {};
    double t = solve_linear(r0, r1, target - marginal(j));
    // The column, from the two rows' CDFs blended at t.
    double tx = u.x * ((1 - t) * r0 + t * r1);
    auto conditional = [&](int i) {
        return (1 - t) * lookup(conditional_, n, row + i, b) +
               t * lookup(conditional_, n, row + nx_ + i, b);
    };
    int i = find_interval(nx_, [&](int k) { return conditional(k) < tx; });
    size_t at = row + i;
    double c0 = (1 - t) * lookup(data_, n, at, b) + t * lookup(data_, n, at + nx_, b),
           c1 = (1 - t) * lookup(data_, n, at + 1, b) +
                t * lookup(data_, n, at + nx_ + 1, b);
    if (!(c0 + c1 > 0)) return {};
    double s = solve_linear(c0, c1, tx - conditional(i));
    return {{(i + s) / (nx_ - 1), (j + t) / (ny_ - 1)},
            ((1 - s) * c0 + s * c1) * (nx_ - 1) * (ny_ - 1) / total,
            true};
}

Tabulated2D::Result Tabulated2D::invert(Point2 p, const double* params) const {
    Blend b = blend(params);
    const size_t n = size_t(nx_) * ny_;
    double x = unit(p.x) * (nx_ - 1), y = unit(p.y) * (ny_ - 1);
    int i = std::min(int(x), nx_ - 2), j = std::min(int(y), ny_ - 2);
    double s = x - i, t = y - j;
    size_t row = size_t(j) * nx_, at = row + i;
    double v00 = lookup(data_, n, at, b), v10 = lookup(data_, n, at + 1, b),
           v01 = lookup(data_, n, at + nx_, b), v11 = lookup(data_, n, at + nx_ + 1, b);
    double c0 = (1 - t) * v00 + t * v01, c1 = (1 - t) * v10 + t * v11;
    double pdf = (1 - s) * c0 + s * c1;
    double r0 = lookup(conditional_, n, row + nx_ - 1, b),
           r1 = lookup(conditional_, n, row + 2 * nx_ - 1, b);
    double row_total = (1 - t) * r0 + t * r1;
    double total = lookup(marginal_, ny_, ny_ - 1, b);
    if (!(row_total > 0) || !(total > 0)) return {};
    double ux = s * (c0 + 0.5 * s * (c1 - c0)) +
                (1 - t) * lookup(conditional_, n, at, b) +
                t * lookup(conditional_, n, at + nx_, b);
    double uy = t * (r0 + 0.5 * t * (r1 - r0)) + lookup(marginal_, ny_, j, b);
    return {{ux / row_total, uy / total}, pdf * (nx_ - 1) * (ny_ - 1) / total, true};
}

}  // namespace snell
