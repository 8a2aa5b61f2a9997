#include "snell/io/params.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include "snell/image/image_io.h"

namespace snell {

void fail_at(const Source& src, const YAML::Mark& mark, const std::string& msg) {
    if (mark.is_null()) throw SceneError(src.file, 0, 0, msg);
    throw SceneError(src.file, mark.line + 1, mark.column + 1, msg);
}

void fail_at(const Source& src, const YAML::Node& node, const std::string& msg) {
    fail_at(src, node.Mark(), msg);
}

std::string warning_at(const Source& src, const YAML::Node& node,
                       const std::string& msg) {
    YAML::Mark m = node.Mark();
    std::ostringstream s;
    s << src.file;
    if (!m.is_null()) s << ':' << m.line + 1 << ':' << m.column + 1;
    s << ": warning: " << msg;
    return s.str();
}

std::string describe(const YAML::Node& node) {
    if (!node.IsDefined() || node.IsNull()) return "nothing";
    if (node.IsSequence()) return "a list of " + std::to_string(node.size());
    if (node.IsMap()) return "a mapping";
    std::string s = node.Scalar();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return "'" + s + "'";
}

namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1,
                               prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

}  // namespace

std::optional<std::string> nearest_name(const std::string& name,
                                        const std::vector<std::string>& known) {
    std::optional<std::string> best;
    size_t best_d = std::numeric_limits<size_t>::max();
    for (const auto& k : known) {
        size_t d = edit_distance(name, k);
        if (d < best_d) best_d = d, best = k;
    }
    if (best && best_d <= std::max<size_t>(2, name.size() / 3)) return best;
    return std::nullopt;
}

std::string suggestion(const std::string& name, const std::vector<std::string>& known) {
    auto n = nearest_name(name, known);
    return n ? " (did you mean '" + *n + "'?)" : "";
}

double read_number(const Source& src, const YAML::Node& node, const std::string& what) {
    if (!node.IsScalar())
        fail_at(src, node, what + ": expected a number, found " + describe(node));
    double v;
    if (!YAML::convert<double>::decode(node, v))
        fail_at(src, node, what + ": expected a number, found " + describe(node));
    if (!std::isfinite(v))
        fail_at(src, node, what + ": expected a finite number, found " + describe(node));
    if (std::abs(v) > kMaxSceneNumber)
        fail_at(src, node,
                what +
                    ": expected a number of magnitude at most 1e30 (larger ones "
                    "overflow once squared), found " +
                    describe(node));
    return v;
}

long long read_integer(const Source& src, const YAML::Node& node,
                       const std::string& what) {
    long long v;
    if (!node.IsScalar() || !YAML::convert<long long>::decode(node, v))
        fail_at(src, node, what + ": expected an integer, found " + describe(node));
    return v;
}

Vector3 read_vector(const Source& src, const YAML::Node& node, const std::string& what) {
    if (!node.IsSequence() || node.size() != 3)
        fail_at(src, node,
                what + ": expected a list of 3 numbers, found " + describe(node));
    return {read_number(src, node[0], what), read_number(src, node[1], what),
            read_number(src, node[2], what)};
}

Color read_color(const Source& src, const YAML::Node& node, const std::string& what) {
    if (node.IsScalar() && !node.Scalar().empty() && node.Scalar()[0] == '#') {
        // '#rrggbb' (or '#rgb'), sRGB-encoded as on the web and in colour pickers:
        // decoded to the linear values snell computes with.
        const std::string& h = node.Scalar();
        auto hex = [](char c) {
            return std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
                   : (c >= 'a' && c <= 'f')                    ? c - 'a' + 10
                   : (c >= 'A' && c <= 'F')                    ? c - 'A' + 10
                                                               : -1;
        };
        bool ok = h.size() == 7 || h.size() == 4;
        for (size_t i = 1; ok && i < h.size(); ++i) ok = hex(h[i]) >= 0;
        if (!ok)
            fail_at(src, node,
                    what +
                        ": expected a colour '#rrggbb' or '#rgb' (hexadecimal digits), "
                        "found " +
                        describe(node));
        double c[3];
        for (int i = 0; i < 3; ++i) {
            int v = h.size() == 7 ? hex(h[1 + 2 * i]) * 16 + hex(h[2 + 2 * i])
                                  : hex(h[1 + i]) * 17;
            c[i] = srgb_decode(v / 255.0);
        }
        return {c[0], c[1], c[2]};
    }
    if (node.IsScalar()) {
        YAML::Node probe = node;
        double unused;
        if (!YAML::convert<double>::decode(probe, unused))
            fail_at(src, node,
                    what +
                        ": expected a colour: [r, g, b] (linear), a number (grey) or "
                        "'#rrggbb' (sRGB), found " +
                        describe(node));
        double s = read_number(src, node, what);
        if (s < 0)
            fail_at(src, node,
                    what + ": expected a colour >= 0, found " + describe(node));
        return Color(s);
    }
    if (!node.IsSequence() || node.size() != 3)
        fail_at(src, node,
                what +
                    ": expected a colour: [r, g, b] (linear), a number (grey) or "
                    "'#rrggbb' (sRGB), found " +
                    describe(node));
    Vector3 v = read_vector(src, node, what);
    for (int i = 0; i < 3; ++i)
        if (v[i] < 0) fail_at(src, node[i], what + ": colour components must be >= 0");
    return {v.x, v.y, v.z};
}

Params::Params(const Source& src, const YAML::Node& node, std::string what)
    : src_(src), node_(node), what_(std::move(what)) {
    if (!node.IsMap())
        fail_at(src, node, what_ + ": expected a mapping, found " + describe(node));
    // YAML forbids a key twice in one mapping, but yaml-cpp keeps the first silently.
    std::vector<std::pair<std::string, YAML::Mark>> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
        if (!it->first.IsScalar()) continue;
        const std::string k = it->first.Scalar();
        for (const auto& [name, mark] : seen)
            if (name == k)
                fail_at(src, it->first,
                        what_ + ": the key '" + k + "' appears twice (first at line " +
                            std::to_string(mark.line + 1) + ", column " +
                            std::to_string(mark.column + 1) + ")");
        seen.emplace_back(k, it->first.Mark());
    }
}

bool Params::has(const std::string& key) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end())
        known_.push_back(key);
    const YAML::Node& n = node_;  // const: lookup must not insert the key
    return n[key].IsDefined();
}

YAML::Node Params::get(const std::string& key) {
    has(key);
    const YAML::Node& n = node_;
    return n[key];
}

YAML::Node Params::require(const std::string& key) {
    YAML::Node n = get(key);
    if (!n.IsDefined() || n.IsNull())
        fail(what_ + ": missing required key '" + key + "'");
    return n;
}

void Params::fail(const std::string& key, const std::string& msg) {
    YAML::Node n = get(key);
    fail_at(src_, n.IsDefined() ? n : node_, what_ + "." + key + ": " + msg);
}

double Params::number(const std::string& key, double def) {
    YAML::Node n = get(key);
    return n.IsDefined() ? read_number(src_, n, what_ + "." + key) : def;
}

double Params::number(const std::string& key) {
    return read_number(src_, require(key), what_ + "." + key);
}

double Params::positive(const std::string& key, double def) {
    double v = number(key, def);
    if (!(v > 0)) fail(key, "expected a number > 0, found " + describe(get(key)));
    return v;
}

double Params::number_in(const std::string& key, double def, double lo, double hi) {
    double v = number(key, def);
    if (!(v >= lo && v <= hi)) {
        std::ostringstream range;
        range << "expected a number in [" << lo << ", " << hi << "], found ";
        fail(key, range.str() + describe(get(key)));
    }
    return v;
}

double Params::positive(const std::string& key) {
    require(key);
    return positive(key, 0);
}

double Params::non_negative(const std::string& key, double def) {
    double v = number(key, def);
    if (v < 0) fail(key, "expected a number >= 0, found " + describe(get(key)));
    return v;
}

long long Params::integer(const std::string& key, long long def, long long lo,
                          long long hi) {
    YAML::Node n = get(key);
    if (!n.IsDefined()) return def;
    long long v = read_integer(src_, n, what_ + "." + key);
    if (v < lo || v > hi)
        fail(key, "expected an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], found " + describe(n));
    return v;
}

bool Params::boolean(const std::string& key, bool def) {
    YAML::Node n = get(key);
    if (!n.IsDefined()) return def;
    bool v;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
        fail(key, "expected true or false, found " + describe(n));
    return v;
}

std::string Params::string(const std::string& key, const std::string& def) {
    YAML::Node n = get(key);
    if (!n.IsDefined()) return def;
    if (!n.IsScalar()) fail(key, "expected a string, found " + describe(n));
    return n.Scalar();
}

std::string Params::string(const std::string& key) {
    require(key);
    return string(key, "");
}

std::string Params::choice(const std::string& key, const std::string& def,
                           const std::vector<std::string>& choices) {
    std::string v = string(key, def);
    if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
        std::string list;
        for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
        fail(key,
             "expected one of " + list + ", found '" + v + "'" + suggestion(v, choices));
    }
    return v;
}

Vector3 Params::vector(const std::string& key, const Vector3& def) {
    YAML::Node n = get(key);
    return n.IsDefined() ? read_vector(src_, n, what_ + "." + key) : def;
}

Vector3 Params::vector(const std::string& key) {
    return read_vector(src_, require(key), what_ + "." + key);
}

Color Params::color(const std::string& key, const Color& def) {
    YAML::Node n = get(key);
    return n.IsDefined() ? read_color(src_, n, what_ + "." + key) : def;
}

void Params::finish() {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
        std::string key = it->first.Scalar();
        if (std::find(known_.begin(), known_.end(), key) == known_.end())
            fail_at(src_, it->first,
                    "unknown key '" + key + "' in " + what_ + suggestion(key, known_));
    }
}

}  // namespace snell
