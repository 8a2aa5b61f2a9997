#include "snell/shading/dispersion.h"

#include <cmath>
#include <cstdio>

namespace snell {

double Dispersion::n(double nm) const {
    double l2 = (nm * 1e-3) * (nm * 1e-3);
    if (law == Law::kCauchy) return c[0] + c[1] / l2;
    double n2 = 1;
    for (int i = 0; i < 3; ++i)
        if (c[i] != 0) n2 += c[i] * l2 / (l2 - c[i + 3]);
    return n2 > 0 ? std::sqrt(n2) : 0;
}

namespace {
struct Glass {
    const char* name;
    Dispersion d;
};
const Glass kGlasses[] = {
    {"BK7",
     {Dispersion::Law::kSellmeier,
      {1.03961212, 0.231792344, 1.01046945, 0.00600069867, 0.0200179144, 103.560653}}},
    {"BaK1",
     {Dispersion::Law::kSellmeier,
      {1.12365662, 0.309276848, 0.881511957, 0.00644742752, 0.0222284402, 107.297751}}},
    {"SF11",
     {Dispersion::Law::kSellmeier,
      {1.73759695, 0.313747346, 1.89878101, 0.013188707, 0.0623068142, 155.23629}}},
    {"fused silica",
     {Dispersion::Law::kSellmeier,
      {0.6961663, 0.4079426, 0.8974794, 0.0684043 * 0.0684043, 0.1162414 * 0.1162414,
       9.896161 * 9.896161}}},
    {"water", {Dispersion::Law::kCauchy, {1.3242, 0.003090}}},
    {"diamond",
     {Dispersion::Law::kSellmeier,
      {0.3306, 4.3356, 0, 0.1750 * 0.1750, 0.1060 * 0.1060, 0}}},
};
}  // namespace

std::optional<Dispersion> named_glass(const std::string& name) {
    for (const Glass& g : kGlasses)
        if (name == g.name) return g.d;
    return std::nullopt;
}

std::vector<std::string> glass_names() {
    std::vector<std::string> v;
    for (const Glass& g : kGlasses) v.emplace_back(g.name);
    return v;
}

std::string dispersion_problem(const Dispersion& d) {
    for (double nm = 360; nm <= 830; nm += 1) {
        double l2 = (nm * 1e-3) * (nm * 1e-3);
        if (d.law == Dispersion::Law::kSellmeier)
            for (int i = 0; i < 3; ++i)
                if (d.c[i] != 0 && std::abs(l2 - d.c[i + 3]) < 1e-9)
                    return "it has a pole at " + std::to_string(nm) + " nm";
        double n = d.n(nm);
        if (!(n >= 1) || !std::isfinite(n)) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "it gives an index of %.4g at %.0f nm", n, nm);
            return std::string(buf) +
                   " (an index of refraction is at least 1 over "
                   "360-830 nm)";
        }
    }
    return "";
}

}  // namespace snell
