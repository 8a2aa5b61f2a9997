#include "test_util.h"

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "snell/image/image_io.h"
#include "snell/io/scene_error.h"
#include "snell/io/scene_loader.h"
#include "snell/render/renderer.h"

namespace snell::test {

std::string source_dir() { return SNELL_SOURCE_DIR; }

std::string mpirun(int ranks) {
    return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
           "OMPI_MCA_rmaps_base_oversubscribe=1 "
           "OMPI_MCA_btl_vader_single_copy_mechanism=none "
           "ASAN_OPTIONS=detect_leaks=0 "
           "mpirun --bind-to none -np " +
           std::to_string(ranks) + " ";
}

MeshData octahedron() {
    MeshData m;
    m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    m.indices = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    return m;
}

std::string temp_dir() {
    // One folder a test process (CTest runs each test in its own, several at once),
    // removed when the process ends.
    struct Folder {
        std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("snell-test-" + std::to_string(::getpid()));
        Folder() { std::filesystem::create_directories(path); }
        ~Folder() {
            std::error_code ignored;
            std::filesystem::remove_all(path, ignored);
        }
    };
    static const Folder folder;
    return folder.path.string();
}

std::unique_ptr<Scene> scene_from(const std::string& yaml) {
    return load_scene_string(yaml, "test.yaml", source_dir() + "/tests/data");
}

Image render_scene(Scene& scene, const std::string& accel, int threads) {
    if (!accel.empty()) scene.options.accelerator = accel;
    scene.options.threads = threads;
    if (!scene.prepare()) throw std::runtime_error("unknown accelerator " + accel);
    return render(scene);
}

Image render_text(const std::string& yaml, const std::string& accel, int threads) {
    auto scene = scene_from(yaml);
    return render_scene(*scene, accel, threads);
}

std::string load_error(const std::string& yaml, const std::string& name) {
    try {
        load_scene_string(yaml, name, source_dir() + "/tests/data");
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

double max_difference(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) return INFINITY;
    double d = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            d = std::max(d, std::abs(a.pixels[i][c] - b.pixels[i][c]));
    return d;
}

std::vector<int> srgb8_differences(const Image& a, const Image& b) {
    std::vector<int> d(a.pixels.size(), 0);
    for (size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            d[i] = std::max(d[i], std::abs(int(to_srgb8(a.pixels[i][c])) -
                                           int(to_srgb8(b.pixels[i][c]))));
    return d;
}

double fraction_differing(const Image& a, const Image& b, double tol) {
    if (a.width != b.width || a.height != b.height) return 1;
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            if (std::abs(a.pixels[i][c] - b.pixels[i][c]) > tol) {
                ++n;
                break;
            }
    return double(n) / a.pixels.size();
}

Transform random_affine(Rng& rng) {
    // One draw per statement or braced list: a call's arguments have no order of
    // evaluation, and the same seed must give the same transform with any compiler.
    auto u = [&] { return rng.uniform() * 2 - 1; };
    double angle = 360 * rng.uniform();
    Vector3 axis{u(), u(), u() + 0.01};
    Transform t = Transform::rotate(angle, axis);
    Vector3 s{0.3 + 1.5 * rng.uniform(), 0.3 + 1.5 * rng.uniform(),
              0.3 + 1.5 * rng.uniform()};
    t = Transform::scale(s.x, s.y, s.z) * t;
    angle = 360 * rng.uniform();
    axis = {u() + 0.01, u(), u()};
    t = Transform::rotate(angle, axis) * t;
    Vector3 d{u(), u(), u()};
    return Transform::translate(d) * t;
}

double gamma_q(double a, double x) {
    if (x <= 0) return 1;
    double gln = std::lgamma(a);
    if (x < a + 1) {
        // The series for P(a, x).
        double ap = a, sum = 1 / a, del = sum;
        for (int n = 0; n < 100000; ++n) {
            ap += 1;
            del *= x / ap;
            sum += del;
            if (std::abs(del) < std::abs(sum) * 1e-15) break;
        }
        return 1 - sum * std::exp(-x + a * std::log(x) - gln);
    }
    // The continued fraction for Q(a, x) (modified Lentz).
    double tiny = 1e-300, b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        double del = d * c;
        h *= del;
        if (std::abs(del - 1) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - gln) * h;
}

double chi_square_p(const std::vector<double>& observed,
                    const std::vector<double>& expected) {
    double chi2 = 0, pool_o = 0, pool_e = 0;
    int cells = 0;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5) {
            pool_o += observed[i];
            pool_e += expected[i];
            continue;
        }
        chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        ++cells;
    }
    if (pool_e > 0 || pool_o > 0) {
        // An observed count where almost nothing was expected is a failure outright.
        if (pool_e < 1e-9) return pool_o > 0 ? 0 : 1;
        chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
        ++cells;
    }
    if (cells < 2) return 1;
    return gamma_q((cells - 1) / 2.0, chi2 / 2);
}

int run(const std::string& command, std::string* output) {
    std::string cmd = command + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return -1;
    std::array<char, 4096> buf;
    std::string out;
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
    int status = pclose(p);
    if (output) *output = out;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void FileTest::SetUp() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("snell-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" +
            std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
}

void FileTest::TearDown() { std::filesystem::remove_all(dir_); }

std::string FileTest::write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
}

std::string FileTest::load_error_of(const std::string& name, const std::string& text) {
    try {
        load_scene_file(write(name, text));
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

}  // namespace snell::test
