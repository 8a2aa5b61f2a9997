// Image statistics for the comparison scripts: `snell-imgstat A` prints the mean of each
// channel; `snell-imgstat A REF` also the relative difference of the means (per
// channel) and the RMSE of A against REF, and `--crop X0 Y0 X1 Y1` limits both to a
// rectangle; `--write OUT` converts A (an EXR to a PNG, say). Any format snell reads.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "snell/image/image_io.h"

int main(int argc, char** argv) {
    std::string a, b, write;
    int crop[4] = {0, 0, -1, -1};
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--write") && i + 1 < argc) {
            write = argv[++i];
        } else if (!std::strcmp(argv[i], "--crop") && i + 4 < argc) {
            for (int k = 0; k < 4; ++k) crop[k] = std::atoi(argv[++i]);
        } else if (a.empty()) {
            a = argv[i];
        } else {
            b = argv[i];
        }
    }
    if (a.empty()) {
        std::fprintf(stderr,
                     "usage: snell-imgstat IMAGE [REFERENCE] [--crop X0 Y0 X1 Y1] "
                     "[--write OUT]\n");
        return 2;
    }
    try {
        snell::Image im = snell::read_image(a), ref;
        if (!write.empty()) snell::write_image(im, write);
        if (!b.empty()) ref = snell::read_image(b);
        if (!b.empty() && (ref.width != im.width || ref.height != im.height)) {
            std::fprintf(stderr, "snell-imgstat: the images differ in size\n");
            return 2;
        }
        int x1 = crop[2] < 0 ? im.width : crop[2], y1 = crop[3] < 0 ? im.height : crop[3];
        double m[3] = {0, 0, 0}, mr[3] = {0, 0, 0}, se = 0;
        long n = 0;
        for (int y = crop[1]; y < y1; ++y)
            for (int x = crop[0]; x < x1; ++x, ++n)
                for (int c = 0; c < 3; ++c) {
                    m[c] += im.at(x, y)[c];
                    if (!b.empty()) {
                        mr[c] += ref.at(x, y)[c];
                        double d = im.at(x, y)[c] - ref.at(x, y)[c];
                        se += d * d;
                    }
                }
        std::printf("mean %.6g %.6g %.6g\n", m[0] / n, m[1] / n, m[2] / n);
        if (!b.empty()) {
            std::printf("reference mean %.6g %.6g %.6g\n", mr[0] / n, mr[1] / n,
                        mr[2] / n);
            std::printf("relative mean difference %+.4f%% %+.4f%% %+.4f%%\n",
                        100 * (m[0] / mr[0] - 1), 100 * (m[1] / mr[1] - 1),
                        100 * (m[2] / mr[2] - 1));
            std::printf("rmse %.6g\n", std::sqrt(se / (3.0 * n)));
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "snell-imgstat: %s\n", e.what());
        return 2;
    }
    return 0;
}
