// Writes fuzz/seeds/vdb (a 6x5x4 puff named "density" and a 3^3 cube named "smoke") with
// the writer the tests use (each file holds a fresh UUID, so a rerun differs in those
// bytes). Built by hand against a release build (one command):
//   g++ -std=c++20 -Isrc -Ibuild/generated fuzz/make-vdb-seeds.cpp -o /tmp/gen
//       build/libsnell.a -lopenvdb -ltbb -lyaml-cpp -lImath-3_1 -lOpenEXR-3_1 -lpng
//       -ljpeg -lz -lpugixml -ltinyobjloader
//   /tmp/gen fuzz/seeds/vdb/puff.vdb fuzz/seeds/vdb/cube.vdb
#include <cmath>
#include <cstdio>

#include "snell/io/vdb_reader.h"
using namespace snell;
int main(int, char** argv) {
    // A 6x5x4 puff and a 3x3x3 cube of ones.
    DensityGrid g;
    g.nx = 6;
    g.ny = 5;
    g.nz = 4;
    g.box = Bounds3(Point3(-1, -1, -1), Point3(1, 0.5, 0.8));
    g.values.resize(g.nx * g.ny * g.nz);
    for (int z = 0; z < g.nz; ++z)
        for (int y = 0; y < g.ny; ++y)
            for (int x = 0; x < g.nx; ++x)
                g.values[(z * g.ny + y) * g.nx + x] =
                    float(std::max(0.0, 1 - 0.1 * ((x - 3) * (x - 3) + (y - 2) * (y - 2) +
                                                   (z - 2) * (z - 2))));
    std::string e = write_vdb_density(argv[1], "density", g);
    DensityGrid c;
    c.nx = c.ny = c.nz = 3;
    c.box = Bounds3(Point3(0, 0, 0), Point3(1, 1, 1));
    c.values.assign(27, 1.0f);
    std::string e2 = write_vdb_density(argv[2], "smoke", c);
    std::printf("%s|%s\n", e.c_str(), e2.c_str());
}
