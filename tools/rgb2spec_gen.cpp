// Writes the RGB-to-spectrum table of src/snell/spectrum/rgb_to_spectrum.h: for each
// channel l that is largest, each z on the table's grid and each pair (x, y) of the
// other channels over z, the sigmoid fit of that colour (Jakob and Hanika 2019). Fits
// start from z near 0.2 and walk up and down in z, each starting from its neighbour's
// solution, which keeps Gauss-Newton in its basin. Usage: rgb2spec_gen OUT.bin
#include <cstdio>
#include <thread>
#include <vector>

#include "snell/spectrum/rgb_to_spectrum.h"
#include "snell/spectrum/sigmoid_fit.h"

using namespace snell;

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: rgb2spec_gen OUT.bin\n");
        return 2;
    }
    constexpr int R = kRgbTableRes;
    std::vector<float> data(R + size_t{3} * R * R * R * 3);
    for (int k = 0; k < R; ++k) data[k] = static_cast<float>(rgb_table_z(k));
    float* coeffs = data.data() + R;
    std::vector<double> worst(3, 0);
    auto fill = [&](int l) {
        for (int j = 0; j < R; ++j) {
            double y = static_cast<double>(j) / (R - 1);
            for (int i = 0; i < R; ++i) {
                double x = static_cast<double>(i) / (R - 1);
                auto walk = [&](int from, int to, int dir, SigmoidCoefficients c) {
                    SigmoidCoefficients first = c;
                    for (int k = from; k != to; k += dir) {
                        double z = rgb_table_z(k);
                        Color rgb;
                        rgb[l] = z;
                        rgb[(l + 1) % 3] = x * z;
                        rgb[(l + 2) % 3] = y * z;
                        SigmoidFit f = fit_sigmoid(rgb, c);
                        c = f.c;
                        if (k == from) first = c;
                        if (z > 0.01) worst[l] = std::max(worst[l], f.residual / z);
                        SigmoidPolynomial p = to_nm(c);
                        size_t o =
                            (((static_cast<size_t>(l) * R + k) * R + j) * R + i) * 3;
                        coeffs[o] = static_cast<float>(p.c0);
                        coeffs[o + 1] = static_cast<float>(p.c1);
                        coeffs[o + 2] = static_cast<float>(p.c2);
                    }
                    return first;
                };
                int start = R / 5;
                SigmoidCoefficients c0 = walk(start, R, 1, {0, 0, 0});
                walk(start, -1, -1, c0);
            }
        }
    };
    std::vector<std::thread> threads;
    for (int l = 0; l < 3; ++l) threads.emplace_back(fill, l);
    for (auto& t : threads) t.join();
    std::string tmp = std::string(argv[1]) + ".tmp";
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f || std::fwrite(data.data(), sizeof(float), data.size(), f) != data.size() ||
        std::fclose(f) != 0 || std::rename(tmp.c_str(), argv[1]) != 0) {
        std::fprintf(stderr, "rgb2spec_gen: cannot write %s\n", argv[1]);
        return 1;
    }
    std::printf("rgb2spec_gen: %d^3 x 3 fits, worst relative RGB residual %.2g\n", R,
                std::max({worst[0], worst[1], worst[2]}));
    return 0;
}
