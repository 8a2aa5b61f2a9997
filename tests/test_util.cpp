#include "test_util.h"

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "snell/io/scene_error.h"
#include "snell/io/scene_loader.h"
#include "snell/render/renderer.h"

namespace snell::test {

std::string source_dir() { return SNELL_SOURCE_DIR; }

std::string temp_dir() {
    auto p = std::filesystem::temp_directory_path() /
             ("snell-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p.string();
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
    auto u = [&] { return rng.uniform() * 2 - 1; };
    Transform t = Transform::rotate(360 * rng.uniform(), {u(), u(), u() + 0.01});
    t = Transform::scale(0.3 + 1.5 * rng.uniform(), 0.3 + 1.5 * rng.uniform(),
                         0.3 + 1.5 * rng.uniform()) *
        t;
    t = Transform::rotate(360 * rng.uniform(), {u() + 0.01, u(), u()}) * t;
    return Transform::translate({u(), u(), u()}) * t;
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

}  // namespace snell::test
