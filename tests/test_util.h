// Helpers shared by the tests: scenes from text, renders, image comparison.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "snell/geometry/triangle_mesh.h"
#include "snell/image/film.h"
#include "snell/math/random.h"
#include "snell/math/transform.h"
#include "snell/scene/scene.h"

namespace snell::test {

// An octahedron of unit radius: a closed mesh with shared vertices, outward winding.
MeshData octahedron();

// A scene from YAML text (relative paths from the source tree's tests/data).
std::unique_ptr<Scene> scene_from(const std::string& yaml);
// Loads, prepares (with `accel` if given) and renders.
Image render_text(const std::string& yaml, const std::string& accel = "",
                  int threads = 0);
Image render_scene(Scene& scene, const std::string& accel = "", int threads = 0);
// The message of the SceneError that loading `yaml` throws, or "" when it loads.
std::string load_error(const std::string& yaml, const std::string& name = "test.yaml");

// Largest absolute channel difference.
double max_difference(const Image& a, const Image& b);
// Each pixel's largest channel difference between a and b (the same size) in steps of
// 8-bit sRGB, as the reference images are stored.
std::vector<int> srgb8_differences(const Image& a, const Image& b);
// Fraction of pixels where some channel differs by more than `tol`.
double fraction_differing(const Image& a, const Image& b, double tol);

// A random affine map: rotations, a non-uniform scale in [0.3, 1.8], a translation.
Transform random_affine(Rng& rng);

// --- statistics for sampling tests ---
// The regularized upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a).
double gamma_q(double a, double x);
// Pearson's chi-square test of observed counts against expected counts (cells expected
// below 5 are pooled, as Mitsuba's ChiSquareTest does): the p-value of the hypothesis
// that the counts follow the expected frequencies.
double chi_square_p(const std::vector<double>& observed,
                    const std::vector<double>& expected);

// Runs a shell command; returns its exit status, stdout+stderr in *output.
int run(const std::string& command, std::string* output = nullptr);
std::string source_dir();
std::string temp_dir();
// The start of a command line that runs `ranks` processes under mpirun as CI runs it:
// as root, on more ranks than cores, in a container (no cross-memory attach), leak
// checks off (Open MPI's own allocations at exit are not snell's).
std::string mpirun(int ranks);

// A fresh folder for each test (removed after it), for tests that write scene files.
class FileTest : public ::testing::Test {
  protected:
    void SetUp() override;
    void TearDown() override;
    // Writes `text` to the folder's file `name`; its path.
    std::string write(const std::string& name, const std::string& text);
    // The message of the SceneError that loading `text` as the file `name` throws, or "".
    std::string load_error_of(const std::string& name, const std::string& text);
    std::filesystem::path dir_;
};

}  // namespace snell::test
