#include "snell/shading/noise.h"

#include <cmath>

namespace snell {
namespace {

// Perlin's permutation of 0..255 (his reference implementation's, which pbrt-v4 uses).
constexpr int kPerm[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225,
    140, 36,  103, 30,  69,  142, 8,   99,  37,  240, 21,  10,  23,  190, 6,   148,
    247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203, 117, 35,  11,  32,
    57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175,
    74,  165, 71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122,
    60,  211, 133, 230, 220, 105, 92,  41,  55,  46,  245, 40,  244, 102, 143, 54,
    65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,  18,  169,
    200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,
    52,  217, 226, 250, 124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212,
    207, 206, 59,  227, 47,  16,  58,  17,  182, 189, 28,  42,  223, 183, 170, 213,
    119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104,
    218, 246, 97,  228, 251, 34,  242, 193, 238, 210, 144, 12,  191, 179, 162, 241,
    81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,  181, 199, 106, 157,
    184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,
    222, 114, 67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180,
};

int perm(int i) { return kPerm[i & 255]; }

// The lattice point's gradient (one of 12 edge directions of a cube, as Perlin picks
// them from the hash's low 4 bits) dotted with the offset d.
double grad(int x, int y, int z, double dx, double dy, double dz) {
    int h = perm(perm(perm(x) + y) + z) & 15;
    double u = h < 8 || h == 12 || h == 13 ? dx : dy;
    double v = h < 4 || h == 12 || h == 13 ? dy : dz;
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

// 6 t^5 - 15 t^4 + 10 t^3: zero first and second derivatives at the lattice.
double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

double lerp(double t, double a, double b) { return (1 - t) * a + t * b; }

Point3 scaled(const Point3& p, double k) { return {p.x * k, p.y * k, p.z * k}; }

}  // namespace

double perlin_noise(const Point3& p) {
    // Coordinates wrapped far from where an int would overflow (the noise repeats every
    // 256 units, so a multiple of 256 changes nothing).
    double c[3] = {std::fmod(p.x, double(1 << 30)), std::fmod(p.y, double(1 << 30)),
                   std::fmod(p.z, double(1 << 30))};
    int i[3];
    double d[3];
    for (int a = 0; a < 3; ++a) {
        double f = std::floor(c[a]);
        i[a] = static_cast<int>(f) & 255;
        d[a] = c[a] - f;
    }
    auto g = [&](int x, int y, int z) {
        return grad(i[0] + x, i[1] + y, i[2] + z, d[0] - x, d[1] - y, d[2] - z);
    };
    double wx = fade(d[0]), wy = fade(d[1]), wz = fade(d[2]);
    double x00 = lerp(wx, g(0, 0, 0), g(1, 0, 0)), x10 = lerp(wx, g(0, 1, 0), g(1, 1, 0));
    double x01 = lerp(wx, g(0, 0, 1), g(1, 0, 1)), x11 = lerp(wx, g(0, 1, 1), g(1, 1, 1));
    return lerp(wz, lerp(wy, x00, x10), lerp(wy, x01, x11));
}

double fbm(const Point3& p, double omega, int octaves) {
    double sum = 0, lambda = 1, o = 1;
    for (int k = 0; k < octaves; ++k) {
        sum += o * perlin_noise(scaled(p, lambda));
        lambda *= 1.99;
        o *= omega;
    }
    return sum;
}

double turbulence(const Point3& p, double omega, int octaves) {
    double sum = 0, lambda = 1, o = 1;
    for (int k = 0; k < octaves; ++k) {
        sum += o * std::abs(perlin_noise(scaled(p, lambda)));
        lambda *= 1.99;
        o *= omega;
    }
    return sum + o * 0.2;
}

double windy(const Point3& p) {
    double wind = fbm(scaled(p, 0.1), 0.5, 3);
    return std::abs(wind) * fbm(p, 0.5, 6);
}

NoiseTexture::NoiseTexture(NoiseKind kind, int octaves, double roughness,
                           std::optional<Transform> texture_from_world)
    : kind_(kind),
      octaves_(octaves),
      roughness_(roughness),
      texture_from_world_(std::move(texture_from_world)) {
    // The mean over many noise periods (the lattice repeats every 256 units; windy's
    // wind every 2560): a fixed set of points, so the figure is the same every run.
    constexpr int n = 24;
    double sum = 0;
    for (int x = 0; x < n; ++x)
        for (int y = 0; y < n; ++y)
            for (int z = 0; z < n; ++z)
                sum += value(Point3((x + 0.318) * 107.3, (y + 0.577) * 107.3,
                                    (z + 0.707) * 107.3));
    average_ = sum / (n * n * n);
}

double NoiseTexture::value(const Point3& p) const {
    switch (kind_) {
        case NoiseKind::kFbm:
            return fbm(p, roughness_, octaves_);
        case NoiseKind::kWrinkled:
            return turbulence(p, roughness_, octaves_);
        case NoiseKind::kWindy:
            return windy(p);
    }
    return 0;
}

Color NoiseTexture::evaluate(const IsectPoint& isect) const {
    Point3 p =
        texture_from_world_ ? (*texture_from_world_)(isect.point) : isect.object_point;
    return Color(value(p));
}

}  // namespace snell
