// Located, checked access to the values of one YAML mapping: every read names what it
// expected and what it found, at the value's file:line:column; every key that no read
// asked for is reported as unknown, with the nearest known key suggested.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "snell/io/scene_error.h"
#include "snell/math/color.h"
#include "snell/math/vector.h"

namespace snell {

// The file a node came from.
struct Source {
    std::string file;  // as the user named it, for messages
    std::string dir;   // folder that relative paths start from
};

[[noreturn]] void fail_at(const Source& src, const YAML::Node& node,
                          const std::string& msg);
[[noreturn]] void fail_at(const Source& src, const YAML::Mark& mark,
                          const std::string& msg);

// "file:line:column: warning: msg", the place of `node` (left out where it has none).
std::string warning_at(const Source& src, const YAML::Node& node, const std::string& msg);

// A short description of what a node holds, for "found ..." in messages.
std::string describe(const YAML::Node& node);
// The known name closest to `name` (edit distance), if it is close enough to suggest.
std::optional<std::string> nearest_name(const std::string& name,
                                        const std::vector<std::string>& known);
// " (did you mean 'x'?)" or "".
std::string suggestion(const std::string& name, const std::vector<std::string>& known);

// Every number a scene gives is finite and at most this in magnitude, so that squared
// lengths and the products of transforms stay finite (a camera at 1e308 once made a NaN
// view direction, and a grid walk that never ended).
constexpr double kMaxSceneNumber = 1e30;

// Scalars read from a node.
double read_number(const Source& src, const YAML::Node& node, const std::string& what);
long long read_integer(const Source& src, const YAML::Node& node,
                       const std::string& what);
Vector3 read_vector(const Source& src, const YAML::Node& node, const std::string& what);
Color read_color(const Source& src, const YAML::Node& node, const std::string& what);

// The entry of a table of named entries (object, material and light types) called
// `name`, or null; and the table's names, in order, for messages and the command line.
template <class Entry>
const Entry* find_named(const std::vector<Entry>& table, const std::string& name) {
    for (const Entry& e : table)
        if (name == e.name) return &e;
    return nullptr;
}
template <class Entry>
std::vector<std::string> names_of(const std::vector<Entry>& table) {
    std::vector<std::string> names;
    for (const Entry& e : table) names.emplace_back(e.name);
    return names;
}

class Params {
  public:
    // `what` names the mapping in messages ("sphere", "camera"). Fails if not a mapping.
    Params(const Source& src, const YAML::Node& node, std::string what);

    const Source& source() const { return src_; }
    const YAML::Node& node() const { return node_; }
    bool has(const std::string& key);
    // The raw value (marks the key as known); undefined node when absent.
    YAML::Node get(const std::string& key);
    YAML::Node require(const std::string& key);

    double number(const std::string& key, double def);
    double number(const std::string& key);
    // Strictly positive / non-negative numbers.
    double positive(const std::string& key, double def);
    double positive(const std::string& key);
    double non_negative(const std::string& key, double def);
    // A number in [lo, hi].
    double number_in(const std::string& key, double def, double lo, double hi);
    long long integer(const std::string& key, long long def, long long lo, long long hi);
    bool boolean(const std::string& key, bool def);
    std::string string(const std::string& key, const std::string& def);
    std::string string(const std::string& key);
    // One of `choices`.
    std::string choice(const std::string& key, const std::string& def,
                       const std::vector<std::string>& choices);
    Vector3 vector(const std::string& key, const Vector3& def);
    Vector3 vector(const std::string& key);
    Point3 point(const std::string& key, const Point3& def) {
        return Point3(vector(key, Vector3(def.x, def.y, def.z)));
    }
    Point3 point(const std::string& key) { return Point3(vector(key)); }
    Color color(const std::string& key, const Color& def);

    // Reports the first key no read asked for.
    void finish();
    [[noreturn]] void fail(const std::string& key, const std::string& msg);
    [[noreturn]] void fail(const std::string& msg) { fail_at(src_, node_, msg); }

  private:
    Source src_;
    YAML::Node node_;
    std::string what_;
    std::vector<std::string> known_;
};

}  // namespace snell
