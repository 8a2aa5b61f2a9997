#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "snell/io/mesh_io.h"

namespace snell {
namespace {

// A number as the file may have written it (any double, not only an int's range).
std::string number(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

}  // namespace

std::vector<std::array<Point3, 16>> read_bpt(const std::string& path,
                                             const std::string& name) {
    std::ifstream in(path);
    if (!in)
        throw MeshError(name +
                        ": error: cannot open the patch file: " + std::strerror(errno));
    // Numbers with their line, for messages.
    std::vector<std::pair<double, int>> tokens;
    std::string line;
    for (int line_no = 1; std::getline(in, line); ++line_no) {
        std::istringstream ls(line);
        std::string word;
        while (ls >> word) {
            char* end = nullptr;
            double v = std::strtod(word.c_str(), &end);
            if (end == word.c_str() || *end != 0 || !std::isfinite(v) ||
                std::abs(v) > 1e30)
                throw MeshError(name + ":" + std::to_string(line_no) +
                                ": error: expected a finite number of magnitude at most "
                                "1e30, found '" +
                                word + "'");
            tokens.emplace_back(v, line_no);
        }
    }
    size_t pos = 0;
    auto next = [&](const char* what) {
        if (pos >= tokens.size())
            throw MeshError(name + ": error: the file ends early: expected " + what);
        return tokens[pos++];
    };
    auto [count, count_line] = next("the number of patches");
    if (count < 1 || count > 1e6 || count != std::floor(count))
        throw MeshError(name + ":" + std::to_string(count_line) +
                        ": error: expected a patch count, found " +
                        std::to_string(count));
    std::vector<std::array<Point3, 16>> patches;
    for (int k = 0; k < static_cast<int>(count); ++k) {
        auto [du, l1] = next("the patch's u degree");
        auto [dv, l2] = next("the patch's v degree");
        if (du != 3 || dv != 3)
            throw MeshError(name + ":" + std::to_string(l1) + ": error: patch " +
                            std::to_string(k) + " has degrees " + number(du) + " " +
                            number(dv) + ": only bicubic (3 3) patches are supported");
        (void)l2;
        std::array<Point3, 16> net;
        for (int i = 0; i < 16; ++i) {
            double x = next("a control point").first, y = next("a control point").first,
                   z = next("a control point").first;
            net[i] = Point3(x, y, z);
        }
        patches.push_back(net);
    }
    if (pos != tokens.size())
        throw MeshError(name + ":" + std::to_string(tokens[pos].second) +
                        ": error: more numbers after the last patch");
    return patches;
}

}  // namespace snell
