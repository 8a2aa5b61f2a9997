// What the front ends that translate other formats into snell YAML (pbrt_scene.cpp,
// mitsuba_scene.cpp) share: matrices as those formats build them, and the YAML values
// snell's loader reads for vectors, colours, transforms and file names.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "snell/io/scene_error.h"
#include "snell/math/color.h"
#include "snell/math/transform.h"

namespace snell::yaml_writer {

// Where in the translated file something is (1-based; 0 leaves it out), and the located
// error a front end throws there.
struct Loc {
    std::string file;
    int line = 0, col = 0;
};
[[noreturn]] inline void fail(const Loc& l, const std::string& msg) {
    throw SceneError(l.file, l.line, l.col, msg);
}
// "file:line:column", for warnings.
inline std::string where(const Loc& l) {
    return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.col);
}

// Where each part of a translated scene came from, so that what the YAML loader finds
// wrong in a part (an image it cannot read, a value out of range) is reported at the
// directive in the translated file, not at a line of YAML the user never saw. A part
// is named by its path in the YAML: "objects/3", "materials/gold", "lights/0",
// "definitions/tree/children/2", "media/fog", "camera".
struct SourceMap {
    std::string file;  // the translated file, for what no part covers
    std::map<std::string, Loc> parts;

    void add(const std::string& path, const Loc& l) { parts.emplace(path, l); }

    // The place of line `line` (1-based) of the YAML text `yaml`: that of the part whose
    // text begins last at or before it (parts are emitted one after another, each
    // section's parts together), or the file alone. The text is read once, at the first
    // call, and must be the same at every call.
    Loc locate(const std::string& yaml, int line) const {
        if (parts.empty() || line <= 0) return {file, 0, 0};
        if (!indexed_) index(yaml);
        auto it = std::upper_bound(
            starts_.begin(), starts_.end(), line,
            [](int l, const std::pair<int, Loc>& s) { return l < s.first; });
        return it == starts_.begin() ? Loc{file, 0, 0} : std::prev(it)->second;
    }

    // A SceneError found in the YAML text `yaml` (shown to the loader as `yaml_name`),
    // moved to the translated file; errors of other files (an included mesh) pass as
    // they are.
    [[noreturn]] void rethrow(const SceneError& e, const std::string& yaml,
                              const std::string& yaml_name) const {
        if (e.file() != yaml_name) throw e;
        Loc l = e.line() > 0 ? locate(yaml, e.line()) : Loc{file, 0, 0};
        throw SceneError(l.file, l.line, l.col, e.message());
    }

    // A warning "yaml_name:line:column: warning: ..." moved the same way.
    std::string relocate(const std::string& warning, const std::string& yaml,
                         const std::string& yaml_name) const {
        std::string head = yaml_name + ":";
        if (warning.rfind(head, 0) != 0) return warning;
        size_t colon = warning.find(": warning: ", head.size());
        if (colon == std::string::npos) return warning;
        int line = 0;
        try {
            line = std::stoi(warning.substr(head.size()));
        } catch (const std::exception&) {
            return warning;
        }
        Loc l = locate(yaml, line);
        std::string at = l.line > 0 ? where(l) : l.file;
        return at + warning.substr(colon);
    }

  private:
    // Each part's first line in the YAML, in order.
    void index(const std::string& yaml) const {
        indexed_ = true;
        YAML::Node root;
        try {
            root = YAML::Load(yaml);
        } catch (const YAML::Exception&) {
            return;
        }
        // Visits mappings and lists of mappings (never the long lists of numbers a
        // mesh holds), depth first.
        auto visit = [&](auto&& self, const YAML::Node& n, const std::string& path,
                         int depth) -> void {
            if (depth > 6) return;
            if (auto it = parts.find(path); it != parts.end())
                starts_.emplace_back(n.Mark().line + 1, it->second);
            std::string prefix = path.empty() ? "" : path + "/";
            if (n.IsMap()) {
                for (auto kv : n)
                    if (kv.first.IsScalar())
                        self(self, kv.second, prefix + kv.first.Scalar(), depth + 1);
            } else if (n.IsSequence() && n.size() > 0 && n[0].IsMap()) {
                for (size_t i = 0; i < n.size(); ++i)
                    self(self, n[i], prefix + std::to_string(i), depth + 1);
            }
        };
        visit(visit, root, "", 0);
        std::stable_sort(starts_.begin(), starts_.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
    }
    mutable bool indexed_ = false;
    mutable std::vector<std::pair<int, Loc>> starts_;
};

// How deep a translated file's includes may nest.
constexpr int kMaxIncludeDepth = 32;

// A matrix from its 16 entries, row by row.
inline Matrix4 rows(std::initializer_list<double> v) {
    Matrix4 m;
    auto it = v.begin();
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) m.m[i][j] = *it++;
    return m;
}

// The determinant of the linear part (negative: the transform mirrors).
inline double det3(const Matrix4& a) {
    const auto& m = a.m;
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// The mirror through x = 0.
inline Matrix4 mirror_x() {
    return rows({-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
}

inline Vector3 apply_point(const Matrix4& a, const Vector3& p) {
    const auto& m = a.m;
    double w = m[3][0] * p.x + m[3][1] * p.y + m[3][2] * p.z + m[3][3];
    return Vector3(m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
                   m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
                   m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]) /
           w;
}

inline Vector3 apply_vector(const Matrix4& a, const Vector3& v) {
    const auto& m = a.m;
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

// [x, y, z] in flow style.
// The orientation part of `a` for an environment map: its linear part when that keeps
// angles (a rotation, with a reflection or a uniform scale), else the nearest rotation
// by Gram-Schmidt (keeping the handedness) and *stretched set; nullopt when singular.
inline std::optional<Matrix4> map_orientation(const Matrix4& m, bool* stretched) {
    Vector3 a = apply_vector(m, {1, 0, 0}), b = apply_vector(m, {0, 1, 0}),
            c = apply_vector(m, {0, 0, 1});
    *stretched = !keeps_angles(m);
    if (*stretched) {
        double det = dot(cross(a, b), c);
        if (!(length(a) > 0) || !(length(cross(a, b)) > 0) || det == 0)
            return std::nullopt;
        a = normalize(a);
        b = normalize(b - a * dot(a, b));
        c = cross(a, b) * (det < 0 ? -1.0 : 1.0);
    }
    Matrix4 r = Matrix4::identity();
    for (int i = 0; i < 3; ++i) r.m[i][0] = a[i], r.m[i][1] = b[i], r.m[i][2] = c[i];
    return r;
}

inline YAML::Node vec_node(const Vector3& v) {
    YAML::Node n(YAML::NodeType::Sequence);
    n.SetStyle(YAML::EmitterStyle::Flow);
    n.push_back(v.x), n.push_back(v.y), n.push_back(v.z);
    return n;
}
inline YAML::Node color_node(const Color& c) { return vec_node({c.r, c.g, c.b}); }

// A `transform:` list of one matrix.
inline YAML::Node matrix_node(const Matrix4& m) {
    YAML::Node v(YAML::NodeType::Sequence);
    v.SetStyle(YAML::EmitterStyle::Flow);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) v.push_back(m.m[i][j]);
    YAML::Node op;
    op["matrix"] = v;
    YAML::Node list(YAML::NodeType::Sequence);
    list.push_back(op);
    return list;
}

// A file the translated scene names (relative to its own folder), as the YAML must name
// it: behind `prefix` (the way from the YAML's folder to the scene's; empty: the same).
inline std::string prefixed(const std::string& prefix, const std::string& file) {
    if (prefix.empty() || std::filesystem::path(file).is_absolute()) return file;
    return (std::filesystem::path(prefix) / file).lexically_normal().generic_string();
}

}  // namespace snell::yaml_writer
