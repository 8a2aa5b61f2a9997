#include "snell/io/mitsuba_scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <pugixml.hpp>
#include <set>
#include <sstream>

#include "snell/io/scene_error.h"
#include "snell/io/yaml_writer.h"
#include "snell/math/transform.h"
#include "snell/shading/metals.h"
#include "snell/spectrum/color_space.h"
#include "snell/spectrum/spectrum.h"

namespace snell {
namespace fs = std::filesystem;

using namespace yaml_writer;

namespace {

// One XML file: its document and the text, to turn node offsets into lines and columns.
struct XmlFile {
    std::string path, text;
    pugi::xml_document doc;
    Loc loc(ptrdiff_t offset) const {
        Loc l{path, 1, 1};
        for (ptrdiff_t i = 0; i < offset && i < static_cast<ptrdiff_t>(text.size());
             ++i) {
            if (text[i] == '\n')
                ++l.line, l.col = 1;
            else
                ++l.col;
        }
        return l;
    }
};

// Mitsuba 3's named indices of refraction (its documentation's table).
const std::map<std::string, double>& named_iors() {
    static const std::map<std::string, double> k = {{"vacuum", 1.0},
                                                    {"helium", 1.00004},
                                                    {"hydrogen", 1.00013},
                                                    {"air", 1.000277},
                                                    {"carbon dioxide", 1.00045},
                                                    {"water", 1.3330},
                                                    {"acetone", 1.36},
                                                    {"ethanol", 1.361},
                                                    {"carbon tetrachloride", 1.461},
                                                    {"glycerol", 1.4729},
                                                    {"benzene", 1.501},
                                                    {"silicone oil", 1.52045},
                                                    {"bromine", 1.661},
                                                    {"water ice", 1.31},
                                                    {"fused quartz", 1.458},
                                                    {"pyrex", 1.470},
                                                    {"acrylic glass", 1.49},
                                                    {"polypropylene", 1.49},
                                                    {"bk7", 1.5046},
                                                    {"sodium chloride", 1.544},
                                                    {"amber", 1.55},
                                                    {"pet", 1.5750},
                                                    {"diamond", 2.419}};
    return k;
}

class Translator {
  public:
    Translator(const std::string& path, std::string prefix)
        : top_(path), prefix_(std::move(prefix)) {
        base_dir_ = fs::path(path).parent_path().string();
        out_.sources.file = path;
        // The image and render settings: the file's, not the part before them.
        out_.sources.add("image", {path, 0, 0});
        out_.sources.add("render", {path, 0, 0});
    }

    MitsubaSceneText run() {
        const XmlFile& f = open(top_, Loc{top_, 0, 0});
        pugi::xml_node scene = f.doc.child("scene");
        if (!scene) fail(Loc{top_, 1, 1}, "expected a <scene> element");
        if (!scene.attribute("version"))
            warn(here(f, scene), "<scene> has no version; read as Mitsuba 3's format");
        defaults(f, scene);
        for (pugi::xml_node n : scene.children()) top_level(f, n, 0);
        return finish(f, scene);
    }

  private:
    // --- files, locations, values ---
    const XmlFile& open(const std::string& path, const Loc& from) {
        auto file = std::make_unique<XmlFile>();
        file->path = path;
        std::ifstream in(path, std::ios::binary);
        if (!in) fail(from, "cannot read '" + path + "'");
        std::stringstream ss;
        ss << in.rdbuf();
        file->text = ss.str();
        pugi::xml_parse_result r =
            file->doc.load_buffer(file->text.data(), file->text.size());
        if (!r) fail(file->loc(r.offset), std::string("XML: ") + r.description());
        files_.push_back(std::move(file));
        return *files_.back();
    }
    static Loc here(const XmlFile& f, const pugi::xml_node& n) {
        return f.loc(n.offset_debug());
    }
    void warn(const Loc& l, const std::string& msg) {
        out_.warnings.push_back(where(l) + ": warning: " + msg);
    }

    void defaults(const XmlFile& f, const pugi::xml_node& scene) {
        for (pugi::xml_node d : scene.children("default")) {
            std::string name = d.attribute("name").as_string();
            if (name.empty()) fail(here(f, d), "<default> needs a name");
            if (!defaults_.count(name))
                defaults_[name] = d.attribute("value").as_string();
        }
    }
    // An attribute's text with $name replaced by its <default>.
    std::string attr(const XmlFile& f, const pugi::xml_node& n, const char* key,
                     const std::string& def = "") {
        pugi::xml_attribute a = n.attribute(key);
        if (!a) return def;
        std::string s = a.as_string(), r;
        for (size_t i = 0; i < s.size(); ++i) {
            if (s[i] != '$') {
                r += s[i];
                continue;
            }
            size_t j = i + 1;
            while (j < s.size() &&
                   (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_'))
                ++j;
            std::string name = s.substr(i + 1, j - i - 1);
            auto it = defaults_.find(name);
            if (it == defaults_.end())
                fail(here(f, n),
                     "'$" + name + "' has no <default name=\"" + name + "\">");
            r += it->second;
            i = j - 1;
        }
        return r;
    }
    std::vector<double> numbers(const XmlFile& f, const pugi::xml_node& n,
                                const std::string& s) {
        std::vector<double> v;
        std::string t = s;
        std::replace(t.begin(), t.end(), ',', ' ');
        std::istringstream in(t);
        std::string word;
        while (in >> word) {
            char* e = nullptr;
            double x = std::strtod(word.c_str(), &e);
            if (e == word.c_str() || *e || !std::isfinite(x))
                fail(here(f, n), "expected numbers, found '" + s + "'");
            v.push_back(x);
        }
        return v;
    }
    double number(const XmlFile& f, const pugi::xml_node& n) {
        auto v = numbers(f, n, attr(f, n, "value"));
        if (v.size() != 1)
            fail(here(f, n), "<" + std::string(n.name()) + " name=\"" +
                                 n.attribute("name").as_string() +
                                 "\">: expected one number");
        return v[0];
    }
    // The number in attribute `key` (0 when absent).
    double one_number(const XmlFile& f, const pugi::xml_node& n, const char* key) {
        auto v = numbers(f, n, attr(f, n, key, "0"));
        if (v.size() != 1)
            fail(here(f, n), std::string("'") + key + "': expected a number");
        return v[0];
    }
    // The child property named `name` (any tag), or an empty node.
    static pugi::xml_node prop(const pugi::xml_node& parent, const char* name) {
        for (pugi::xml_node c : parent.children())
            if (std::string(c.attribute("name").as_string()) == name) return c;
        return {};
    }
    double float_prop(const XmlFile& f, const pugi::xml_node& parent, const char* name,
                      double def) {
        pugi::xml_node p = prop(parent, name);
        if (!p) return def;
        used(p);
        if (std::string(p.name()) == "texture") {
            warn(here(f, p),
                 std::string("'") + name + "': a texture is read as its default");
            return def;
        }
        return number(f, p);
    }
    // A whole-number property in [lo, hi] (checked before its conversion: a number past
    // int's range has none), else an error at the property with the value as written.
    // The bounds lie just beyond the setting's own range, which the loader checks.
    int int_prop(const XmlFile& f, const pugi::xml_node& parent, const char* name,
                 double def, int lo, int hi) {
        double v = float_prop(f, parent, name, def);
        if (!(v >= lo && v <= hi)) {
            std::ostringstream text;
            text << v;
            fail(here(f, prop(parent, name)),
                 std::string("'") + name + "': " + text.str() + " is out of range");
        }
        return static_cast<int>(v);
    }
    std::string string_prop(const XmlFile& f, const pugi::xml_node& parent,
                            const char* name, const std::string& def) {
        pugi::xml_node p = prop(parent, name);
        if (!p) return def;
        used(p);
        return attr(f, p, "value");
    }
    bool bool_prop(const XmlFile& f, const pugi::xml_node& parent, const char* name,
                   bool def) {
        pugi::xml_node p = prop(parent, name);
        if (!p) return def;
        used(p);
        std::string v = attr(f, p, "value");
        if (v != "true" && v != "false")
            fail(here(f, p), std::string("'") + name + "': expected true or false");
        return v == "true";
    }
    void used(const pugi::xml_node& n) { used_.insert(n.internal_object()); }

    // A colour property (rgb, spectrum, a texture) as a snell value; `reflectance`
    // selects how a tabulated spectrum becomes RGB.
    YAML::Node color_prop(const XmlFile& f, const pugi::xml_node& parent,
                          const char* name, const YAML::Node& def, bool reflectance) {
        pugi::xml_node p = prop(parent, name);
        if (!p) return def;
        used(p);
        std::string tag = p.name();
        if (tag == "float") return YAML::Node(number(f, p));
        if (tag == "rgb") {
            auto v = numbers(f, p, attr(f, p, "value"));
            if (v.size() == 1) return YAML::Node(v[0]);
            if (v.size() != 3) fail(here(f, p), "<rgb>: expected one or three numbers");
            return color_node({v[0], v[1], v[2]});
        }
        if (tag == "spectrum") {
            std::string v = attr(f, p, "value");
            if (v.find(':') == std::string::npos) {
                auto x = numbers(f, p, v);
                if (x.size() != 1)
                    fail(here(f, p), "<spectrum>: expected a value or nm:value pairs");
                return YAML::Node(x[0]);
            }
            std::vector<double> pairs;
            std::string t = v;
            std::replace(t.begin(), t.end(), ',', ' ');
            std::istringstream in(t);
            std::string item;
            while (in >> item) {
                size_t c = item.find(':');
                if (c == std::string::npos)
                    fail(here(f, p), "<spectrum>: expected nm:value pairs");
                auto a = numbers(f, p, item.substr(0, c)),
                     b = numbers(f, p, item.substr(c + 1));
                if (a.size() != 1 || b.size() != 1)
                    fail(here(f, p), "<spectrum>: expected nm:value pairs");
                pairs.push_back(a[0]), pairs.push_back(b[0]);
            }
            if (pairs.size() < 4)
                fail(here(f, p), "<spectrum>: expected two pairs or more");
            for (size_t i = 2; i < pairs.size(); i += 2)
                if (!(pairs[i] > pairs[i - 2]))
                    fail(here(f, p), "<spectrum>: the wavelengths must increase");
            return color_node(tabulated_spectrum_rgb(pairs, !reflectance));
        }
        if (tag == "texture") return texture(f, p);
        if (tag == "ref") {
            std::string id = attr(f, p, "id");
            auto it = textures_.find(id);
            if (it == textures_.end())
                fail(here(f, p), "no texture with id '" + id + "'");
            return YAML::Clone(it->second);
        }
        fail(here(f, p),
             std::string("'") + name + "': expected a colour, not <" + tag + ">");
    }

    std::string file_name(const std::string& f) const { return prefixed(prefix_, f); }

    // --- transforms ---
    Matrix4 transform(const XmlFile& f, const pugi::xml_node& t) {
        Matrix4 m = Matrix4::identity();
        for (pugi::xml_node op : t.children()) {
            std::string k = op.name();
            auto xyz = [&](double def) {
                if (op.attribute("value")) {
                    auto v = numbers(f, op, attr(f, op, "value"));
                    if (v.size() == 1) return Vector3(v[0], v[0], v[0]);
                    if (v.size() != 3)
                        fail(here(f, op), "<" + k + ">: expected 1 or 3 numbers");
                    return Vector3(v[0], v[1], v[2]);
                }
                auto get = [&](const char* a) {
                    std::string s = attr(f, op, a);
                    if (s.empty()) return def;
                    auto v = numbers(f, op, s);
                    if (v.size() != 1)
                        fail(here(f, op), "<" + k + ">: " + a + " is not a number");
                    return v[0];
                };
                return Vector3(get("x"), get("y"), get("z"));
            };
            Matrix4 s;
            if (k == "translate") {
                Vector3 d = xyz(0);
                s = rows({1, 0, 0, d.x, 0, 1, 0, d.y, 0, 0, 1, d.z, 0, 0, 0, 1});
            } else if (k == "scale") {
                Vector3 d = xyz(1);
                if (d.x == 0 || d.y == 0 || d.z == 0)
                    fail(here(f, op), "<scale>: a zero factor");
                s = rows({d.x, 0, 0, 0, 0, d.y, 0, 0, 0, 0, d.z, 0, 0, 0, 0, 1});
            } else if (k == "rotate") {
                Vector3 axis = xyz(0);
                if (op.attribute("value") == nullptr && !op.attribute("x") &&
                    !op.attribute("y") && !op.attribute("z"))
                    fail(here(f, op), "<rotate>: expected an axis (x, y, z or value)");
                if (!(length(axis) > 0))
                    fail(here(f, op), "<rotate>: the axis is the zero vector");
                auto a = numbers(f, op, attr(f, op, "angle", "0"));
                if (a.size() != 1) fail(here(f, op), "<rotate>: expected an angle");
                s = Transform::rotate(a[0], axis).matrix();
            } else if (k == "matrix") {
                auto v = numbers(f, op, attr(f, op, "value"));
                if (v.size() != 16 && v.size() != 9)
                    fail(here(f, op), "<matrix>: expected 16 (or 9) numbers");
                if (v.size() == 9)
                    s = rows({v[0], v[1], v[2], 0, v[3], v[4], v[5], 0, v[6], v[7], v[8],
                              0, 0, 0, 0, 1});
                else
                    s = rows({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9],
                              v[10], v[11], v[12], v[13], v[14], v[15]});
                if (!s.inverse()) fail(here(f, op), "<matrix>: singular");
            } else if (k == "lookat") {
                auto o = numbers(f, op, attr(f, op, "origin")),
                     tg = numbers(f, op, attr(f, op, "target")),
                     up = numbers(f, op, attr(f, op, "up", "0 1 0"));
                if (o.size() != 3 || tg.size() != 3 || up.size() != 3)
                    fail(here(f, op),
                         "<lookat>: expected origin, target and up of three numbers");
                Vector3 eye(o[0], o[1], o[2]), dir = Vector3(tg[0], tg[1], tg[2]) - eye;
                if (!(length(dir) > 0))
                    fail(here(f, op), "<lookat>: origin and target coincide");
                dir = normalize(dir);
                Vector3 left = cross(normalize(Vector3(up[0], up[1], up[2])), dir);
                if (!(length(left) > 0))
                    fail(here(f, op), "<lookat>: up is parallel to the view");
                left = normalize(left);
                Vector3 nup = cross(dir, left);
                s = rows({left.x, nup.x, dir.x, eye.x, left.y, nup.y, dir.y, eye.y,
                          left.z, nup.z, dir.z, eye.z, 0, 0, 0, 1});
            } else {
                fail(here(f, op), "<transform>: unknown operation <" + k + ">");
            }
            m = s * m;  // each operation acts after the ones before it
        }
        return m;
    }
    Matrix4 to_world(const XmlFile& f, const pugi::xml_node& n) {
        for (pugi::xml_node c : n.children("transform"))
            if (std::string(c.attribute("name").as_string()) == "to_world") {
                used(c);
                return transform(f, c);
            }
        return Matrix4::identity();
    }

    // --- the scene's elements ---
    void top_level(const XmlFile& f, const pugi::xml_node& n, int depth) {
        if (n.type() != pugi::node_element) return;
        std::string tag = n.name();
        if (tag == "default") return;
        if (tag == "include") {
            if (depth >= kMaxIncludeDepth)
                fail(here(f, n), "<include>s nest deeper than 32 files");
            std::string file = attr(f, n, "filename");
            fs::path p = fs::path(file).is_absolute() ? fs::path(file)
                                                      : fs::path(base_dir_) / file;
            const XmlFile& g = open(p.string(), here(f, n));
            pugi::xml_node root = g.doc.child("scene");
            if (!root) fail(Loc{g.path, 1, 1}, "expected a <scene> element");
            defaults(g, root);
            for (pugi::xml_node c : root.children()) top_level(g, c, depth + 1);
        } else if (tag == "integrator") {
            integrator(f, n);
        } else if (tag == "sensor") {
            sensor_ = n, sensor_file_ = &f;
            out_.sources.add("camera", here(f, n));
            // A mirroring camera transform is matched by mirroring the world (snell's
            // camera cannot mirror), for the shapes that follow.
            if (det3(to_world(f, n)) < 0) {
                mirror_ = mirror_x();
                warn(here(f, n),
                     "the camera's to_world mirrors: the scene is mirrored to match");
                if (objects_.size() > 0)
                    fail(here(f, n), "a mirroring <sensor> must come before the shapes");
            }
        } else if (tag == "bsdf") {
            std::string id = attr(f, n, "id");
            YAML::Node m = bsdf(f, n);
            if (id.empty()) {
                warn(here(f, n), "a <bsdf> without an id is never used");
            } else {
                materials_[id] = m;
                out_.sources.add("materials/" + id, here(f, n));
            }
        } else if (tag == "texture") {
            std::string id = attr(f, n, "id");
            textures_[id] = texture(f, n);
        } else if (tag == "shape") {
            shape(f, n, &objects_, "objects/");
        } else if (tag == "emitter") {
            emitter(f, n);
        } else if (tag == "medium") {
            std::string id = attr(f, n, "id");
            if (id.empty()) fail(here(f, n), "a top-level <medium> needs an id");
            medium(f, n, id);
        } else {
            warn(here(f, n), "<" + tag + "> is not read");
        }
    }

    void integrator(const XmlFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        pugi::xml_node inner = n;
        if (type == "aov" || type == "moment") {
            warn(here(f, n),
                 "integrator '" + type + "': its nested integrator is rendered");
            inner = n.child("integrator");
            if (!inner) inner = n;
            type = attr(f, inner, "type", "path");
        }
        static const std::map<std::string, std::string> kMap = {{"path", "path"},
                                                                {"volpath", "volpath"},
                                                                {"volpathmis", "volpath"},
                                                                {"direct", "path"},
                                                                {"ptracer", "bdpt"}};
        auto it = kMap.find(type);
        integrator_ = it != kMap.end() ? it->second : "path";
        if (it == kMap.end())
            warn(here(f, n), "integrator '" + type + "' is rendered by snell's path");
        // Mitsuba counts path vertices (1: emitters seen directly, 2: direct light);
        // snell counts bounces after the camera's hit (0: direct light).
        int md = int_prop(f, inner, "max_depth", -1, -1, 1 << 20);
        if (type == "direct") md = 2;
        if (md < 0) md = 1000;
        if (md < 2) warn(here(f, n), "max_depth below 2 is read as direct lighting");
        max_depth_ = std::max(md - 2, 0);
        rr_depth_ = int_prop(f, inner, "rr_depth", 5, -1, 1 << 20);
        float_prop(f, inner, "hide_emitters", 0);
    }

    YAML::Node bsdf(const XmlFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        YAML::Node m;
        auto alpha = [&](YAML::Node& out) {
            std::string dist = string_prop(f, n, "distribution", "beckmann");
            if (dist == "beckmann")
                out["distribution"] = "beckmann";
            else if (dist != "ggx")
                warn(here(f, n),
                     "'" + type + "': the " + dist +
                         " distribution is rendered as GGX of the same alpha");
            if (prop(n, "alpha_u") || prop(n, "alpha_v")) {
                out["roughness_u"] = float_prop(f, n, "alpha_u", 0.1);
                out["roughness_v"] = float_prop(f, n, "alpha_v", 0.1);
            } else {
                out["roughness"] = float_prop(f, n, "alpha", 0.1);
            }
        };
        auto ior = [&](const char* key, double def) {
            pugi::xml_node p = prop(n, key);
            if (!p) return def;
            used(p);
            std::string v = attr(f, p, "value");
            auto it = named_iors().find(v);
            if (it != named_iors().end()) return it->second;
            return number(f, p);
        };
        if (type == "diffuse") {
            m["type"] = "diffuse";
            m["reflectance"] = color_prop(f, n, "reflectance", YAML::Node(0.5), true);
        } else if (type == "dielectric" || type == "roughdielectric" ||
                   type == "thindielectric") {
            m["type"] = "dielectric";
            double in = ior("int_ior", 1.5046), ex = ior("ext_ior", 1.000277);
            if (std::abs(ex - 1) > 1e-3)
                warn(here(f, n),
                     "'ext_ior' is not read: the medium outside comes from the "
                     "objects around it");
            m["ior"] = in < 1 ? 1.0 : in;
            if (in < 1) warn(here(f, n), "an 'int_ior' below 1 is read as 1");
            if (type == "thindielectric") m["thin"] = true;
            if (type == "roughdielectric") alpha(m);
            if (prop(n, "specular_transmittance"))
                m["tint"] =
                    color_prop(f, n, "specular_transmittance", YAML::Node(1.0), true);
            if (pugi::xml_node sr = prop(n, "specular_reflectance")) {
                used(sr);
                warn(here(f, n), "'specular_reflectance' is not read");
            }
        } else if (type == "conductor" || type == "roughconductor") {
            std::string name = string_prop(f, n, "material", "none");
            bool known = false;
            for (const auto& k : metal_names()) known |= k == name;
            if (prop(n, "eta") || prop(n, "k")) {
                m["type"] = "conductor";
                // Unbounded values: a tabulated one's colour under D65 (flat is flat).
                m["eta"] = color_prop(f, n, "eta", YAML::Node(0.0), true);
                m["k"] = color_prop(f, n, "k", YAML::Node(1.0), true);
            } else if (known) {
                m["type"] = "conductor";
                m["metal"] = name;
            } else {
                if (name != "none")
                    warn(here(f, n),
                         "the metal '" + name + "' is not known here; a perfect mirror");
                // Mitsuba's 'none': a perfect mirror.
                m["type"] = "phong";
                m["diffuse"] = 0;
                m["ambient"] = 0;
                m["reflect"] = 1;
                if (type == "roughconductor")
                    warn(here(f, n), "a rough perfect mirror is rendered smooth");
                type = "conductor";
            }
            if (type == "roughconductor") alpha(m);
            if (pugi::xml_node sr = prop(n, "specular_reflectance")) {
                used(sr);
                warn(here(f, n), "'specular_reflectance' is not read");
            }
        } else if (type == "plastic" || type == "roughplastic") {
            m["type"] = "plastic";
            m["reflectance"] =
                color_prop(f, n, "diffuse_reflectance", YAML::Node(0.5), true);
            m["ior"] = ior("int_ior", 1.49);
            ior("ext_ior", 1.000277);
            bool_prop(f, n, "nonlinear", false);
            if (type == "roughplastic") {
                std::string dist = string_prop(f, n, "distribution", "beckmann");
                if (dist != "ggx")
                    warn(here(f, n), "roughplastic: the " + dist +
                                         " distribution is rendered as GGX");
                m["roughness"] = float_prop(f, n, "alpha", 0.1);
            }
        } else if (type == "measured") {
            // An RGL database BRDF, the file pbrt-v4 reads too. Mitsuba's is black seen
            // from behind unless wrapped in "twosided"; snell's has both sides.
            std::string file = string_prop(f, n, "filename", "");
            if (file.empty()) fail(here(f, n), "measured: expected a 'filename'");
            m["type"] = "measured";
            m["file"] = file_name(file);
        } else if (type == "twosided" || type == "mask" || type == "bumpmap" ||
                   type == "normalmap") {
            pugi::xml_node inner = n.child("bsdf");
            YAML::Node base;
            if (inner) {
                base = bsdf(f, inner);
            } else if (pugi::xml_node r = n.child("ref")) {
                std::string id = attr(f, r, "id");
                if (!materials_.count(id))
                    fail(here(f, r), "no <bsdf> with id '" + id + "'");
                base = YAML::Clone(materials_[id]);
            } else {
                fail(here(f, n), type + ": expected a nested <bsdf>");
            }
            if (type == "mask") {  // a stochastic cut-out of the inner BSDF
                YAML::Node o = color_prop(f, n, "opacity", YAML::Node(0.5), false);
                if (!base.IsMap()) base = YAML::Clone(materials_[base.Scalar()]);
                if (!(o.IsScalar() && o.as<double>() >= 1)) base["alpha"] = o;
            }
            if (type == "bumpmap") warn(here(f, n), "bumpmap: the bump is not read");
            if (type == "normalmap") {
                pugi::xml_node t = prop(n, "normalmap");
                std::string file = t ? string_prop(f, t, "filename", "") : "";
                if (t) used(t);
                if (!file.empty() && base.IsMap() && !base["normal_map"])
                    base["normal_map"] = file_name(file);
            }
            return base;
        } else if (type == "blendbsdf") {
            YAML::Node list(YAML::NodeType::Sequence);
            for (pugi::xml_node c : n.children()) {
                std::string t = c.name();
                if (t == "bsdf") {
                    list.push_back(bsdf(f, c));
                } else if (t == "ref") {
                    std::string id = attr(f, c, "id");
                    if (!materials_.count(id))
                        fail(here(f, c), "no <bsdf> with id '" + id + "'");
                    list.push_back(id);
                }
            }
            if (list.size() != 2)
                fail(here(f, n), "blendbsdf: expected two nested bsdfs");
            m["type"] = "mix";
            m["materials"] = list;
            pugi::xml_node w = prop(n, "weight");
            if (w && std::string(w.name()) != "float") {
                used(w);
                m["amount"] = color_prop(f, n, "weight", YAML::Node(0.5), true);
            } else {
                m["amount"] = float_prop(f, n, "weight", 0.5);
            }
        } else if (type == "null") {
            // Index-matched: rays pass (a medium's boundary, without a surface).
            m["type"] = "interface";
        } else if (type == "principled") {
            m["type"] = "principled";
            m["base_color"] = color_prop(f, n, "base_color", YAML::Node(0.5), true);
            m["metallic"] = float_prop(f, n, "metallic", 0);
            m["roughness"] = float_prop(f, n, "roughness", 0.5);
            m["transmission"] = float_prop(f, n, "spec_trans", 0);
            m["ior"] = float_prop(f, n, "eta", 1.5);
        } else {
            warn(here(f, n), "the bsdf '" + type + "' is not read; diffuse 0.5 instead");
            m["type"] = "diffuse";
            m["reflectance"] = 0.5;
        }
        unused(f, n, "bsdf '" + type + "'");
        return m;
    }

    YAML::Node texture(const XmlFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        used(n);
        YAML::Node t;
        if (type == "bitmap") {
            std::string file = string_prop(f, n, "filename", "");
            if (file.empty()) fail(here(f, n), "bitmap: expected a 'filename'");
            t["type"] = "image";
            t["file"] = file_name(file);
            for (const char* k : {"filter_type", "wrap_mode", "raw", "format"})
                string_prop(f, n, k, "");
            if (prop(n, "to_uv"))
                used(prop(n, "to_uv")), warn(here(f, n), "bitmap: 'to_uv' is not read");
        } else if (type == "checkerboard") {
            warn(here(f, n),
                 "checkerboard: Mitsuba's checks are in (u, v); snell's checker is "
                 "3D in the object's frame");
            t["type"] = "checker";
            t["a"] = color_prop(f, n, "color0", YAML::Node(0.4), true);
            t["b"] = color_prop(f, n, "color1", YAML::Node(0.2), true);
            t["scale"] = 0.5;
            if (prop(n, "to_uv")) used(prop(n, "to_uv"));
        } else {
            warn(here(f, n), "the texture '" + type + "' is not read; 0.5 instead");
            return YAML::Node(0.5);
        }
        unused(f, n, "texture '" + type + "'");
        return t;
    }

    void emitter(const XmlFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        YAML::Node l;
        Matrix4 m = mirror_ * to_world(f, n);
        auto point_of = [&](const char* key, const Vector3& def) {
            pugi::xml_node p = prop(n, key);
            if (!p) return apply_point(m, def);
            used(p);
            std::vector<double> v;
            if (p.attribute("value")) {
                v = numbers(f, p, attr(f, p, "value"));
            } else {
                for (const char* a : {"x", "y", "z"}) {
                    auto c = numbers(f, p, attr(f, p, a, "0"));
                    v.push_back(c.empty() ? 0 : c[0]);
                }
            }
            if (v.size() != 3)
                fail(here(f, p), std::string("'") + key + "': expected three numbers");
            return apply_point(mirror_, Vector3(v[0], v[1], v[2]));
        };
        auto intensity = [&](const char* key) {
            YAML::Node v = color_prop(f, n, key, YAML::Node(1.0), false);
            if (!v.IsScalar() && !v.IsSequence())
                fail(here(f, n),
                     std::string("'") + key + "': a light's value cannot be a texture");
            l["color"] = v;
            l["intensity"] = float_prop(f, n, "scale", 1);
        };
        if (type == "point") {
            l["type"] = "point";
            l["position"] = vec_node(point_of("position", {0, 0, 0}));
            intensity("intensity");
        } else if (type == "spot") {
            l["type"] = "spot";
            l["position"] = vec_node(apply_point(m, {0, 0, 0}));
            l["direction"] = vec_node(apply_vector(m, {0, 0, 1}));
            double cutoff = float_prop(f, n, "cutoff_angle", 20);
            double beam = float_prop(f, n, "beam_width", cutoff * 3 / 4);
            if (!(cutoff > 0 && cutoff < 180))
                fail(here(f, n), "spot: 'cutoff_angle' must be in (0, 180)");
            l["angle"] = cutoff;
            l["inner_angle"] = std::clamp(beam, 0.0, cutoff);
            intensity("intensity");
        } else if (type == "directional") {
            l["type"] = "directional";
            pugi::xml_node d = prop(n, "direction");
            Vector3 dir;
            if (d) {
                used(d);
                auto v = numbers(f, d, attr(f, d, "value"));
                if (v.size() != 3)
                    fail(here(f, d), "'direction': expected three numbers");
                dir = apply_vector(mirror_, Vector3(v[0], v[1], v[2]));
            } else {
                dir = apply_vector(m, {0, 0, 1});
            }
            if (!(length(dir) > 0))
                fail(here(f, n), "directional: the direction is zero");
            l["direction"] = vec_node(dir);
            intensity("irradiance");
        } else if (type == "constant") {
            l["type"] = "environment";
            intensity("radiance");
        } else if (type == "envmap") {
            l["type"] = "environment";
            std::string file = string_prop(f, n, "filename", "");
            if (file.empty()) fail(here(f, n), "envmap: expected a 'filename'");
            l["file"] = file_name(file);
            l["intensity"] = float_prop(f, n, "scale", 1);
            // Mitsuba's column u looks along phi = 2 pi u from -z toward +x, snell's
            // along 2 pi (u - 1/2): the map turned half a turn about y, then to_world.
            bool stretched = false;
            std::optional<Matrix4> r = map_orientation(m, &stretched);
            if (!r) fail(here(f, n), "envmap: its to_world is singular");
            if (stretched)
                warn(here(f, n),
                     "envmap: its to_world stretches directions; read as the nearest "
                     "rotation");
            l["transform"] = matrix_node(
                *r * rows({-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1}));
        } else if (type == "area") {
            fail(here(f, n), "an area emitter belongs inside a <shape>");
        } else {
            warn(here(f, n), "the emitter '" + type + "' is not read");
            return;
        }
        unused(f, n, "emitter '" + type + "'");
        out_.sources.add("lights/" + std::to_string(lights_.size()), here(f, n));
        lights_.push_back(l);
    }

    // A homogeneous or heterogeneous medium. The heterogeneous one's sigma_t may be a
    // gridvolume (a .vol file, which snell's grid medium reads) or a constvolume; its
    // albedo a constant (snell's grid media scale one sigma_a and sigma_s).
    void medium(const XmlFile& f, const pugi::xml_node& n, const std::string& name) {
        std::string type = attr(f, n, "type");
        if (type != "homogeneous" && type != "heterogeneous") {
            warn(here(f, n), "the medium '" + type +
                                 "' is not read (snell reads homogeneous and "
                                 "heterogeneous)");
            return;
        }
        double scale = float_prop(f, n, "scale", 1);
        pugi::xml_node grid;  // sigma_t's gridvolume, if any
        auto as_color = [&](const pugi::xml_node& at, const char* key,
                            const YAML::Node& v) {
            if (v.IsScalar()) return Color(v.as<double>());
            if (!v.IsSequence())
                fail(here(f, at),
                     std::string("medium: '") + key + "' cannot be a texture");
            return Color(v[0].as<double>(), v[1].as<double>(), v[2].as<double>());
        };
        auto rgb = [&](const char* key, double def) {
            pugi::xml_node v = prop(n, key);
            if (!v || std::string(v.name()) != "volume")
                return as_color(n, key, color_prop(f, n, key, YAML::Node(def), true));
            used(v);
            std::string vt = attr(f, v, "type");
            if (vt == "constvolume") {
                Color c =
                    as_color(v, key, color_prop(f, v, "value", YAML::Node(1.0), true));
                to_world(f, v);  // a constant is the same everywhere
                unused(f, v, "constvolume");
                return c;
            }
            if (vt != "gridvolume")
                fail(here(f, v), "the volume '" + vt +
                                     "' is not read (snell reads gridvolume and "
                                     "constvolume)");
            if (type == "heterogeneous" && std::string(key) == "sigma_t") {
                grid = v;
                return Color(1);
            }
            warn(here(f, v), std::string("a gridvolume for '") + key +
                                 "' is not read (snell's grid media vary sigma_t only): "
                                 "its default is used");
            for (pugi::xml_node c : v.children()) used(c);
            return Color(def);
        };
        Color st = rgb("sigma_t", 1) * scale, albedo = rgb("albedo", 0.75);
        YAML::Node m;
        if (grid) {
            std::string file = string_prop(f, grid, "filename", "");
            if (file.empty()) fail(here(f, grid), "gridvolume: expected a 'filename'");
            m["type"] = "grid";
            m["file"] = file_name(file);
            // Mitsuba 3 puts the grid in the unit cube, placed by to_world, unless told
            // to use the file's own box.
            if (!bool_prop(f, grid, "use_grid_bbox", false)) {
                m["min"] = vec_node({0, 0, 0});
                m["max"] = vec_node({1, 1, 1});
            }
            m["transform"] = matrix_node(mirror_ * to_world(f, grid));
            if (string_prop(f, grid, "filter_type", "trilinear") != "trilinear")
                warn(here(f, grid),
                     "gridvolume: filter_type 'nearest' is read as "
                     "trilinear");
            if (string_prop(f, grid, "wrap_mode", "clamp") != "clamp")
                warn(here(f, grid),
                     "gridvolume: the wrap_mode is read as clamp (the "
                     "grid is not repeated)");
            bool_prop(f, grid, "raw", false);
            bool_prop(f, grid, "accel", true);
            float_prop(f, grid, "max_value", 0);
            unused(f, grid, "gridvolume");
        }
        m["sigma_a"] = color_node(st * (Color(1) - albedo));
        m["sigma_s"] = color_node(st * albedo);
        double g = 0;
        if (pugi::xml_node ph = n.child("phase")) {
            used(ph);
            std::string pt = attr(f, ph, "type");
            if (pt == "hg")
                g = float_prop(f, ph, "g", 0.8);
            else if (pt != "isotropic")
                warn(here(f, ph), "the phase function '" + pt + "' is read as isotropic");
        }
        m["g"] = g;
        bool_prop(f, n, "sample_emitters", true);
        bool_prop(f, n, "has_spectral_extinction", true);
        unused(f, n, "medium");
        media_[name] = m;
        out_.sources.add("media/" + name, here(f, n));
    }

    // Adds the shape to `into`, the list at the YAML path `list` ("objects/", or a
    // shapegroup's "definitions/ID/children/").
    void shape(const XmlFile& f, const pugi::xml_node& n, YAML::Node* into,
               const std::string& list) {
        std::string type = attr(f, n, "type");
        Matrix4 world =
            (into == &objects_ ? mirror_ : Matrix4::identity()) * to_world(f, n);
        Matrix4 local = Matrix4::identity();
        YAML::Node obj;
        bool closed = true;
        if (type == "obj" || type == "ply") {
            std::string file = string_prop(f, n, "filename", "");
            if (file.empty()) fail(here(f, n), type + ": expected a 'filename'");
            obj["type"] = "mesh";
            obj["file"] = file_name(file);
            if (bool_prop(f, n, "face_normals", false)) obj["smooth"] = false;
            if (bool_prop(f, n, "flip_normals", false))
                warn(here(f, n), type + ": 'flip_normals' is not read");
            closed = false;
        } else if (type == "serialized") {
            std::string file = string_prop(f, n, "filename", "");
            if (file.empty()) fail(here(f, n), "serialized: expected a 'filename'");
            obj["type"] = "mesh";
            obj["file"] = file_name(file);
            if (int index = int_prop(f, n, "shape_index", 0, -1, 1 << 30); index != 0)
                obj["shape_index"] = index;
            if (bool_prop(f, n, "face_normals", false)) obj["smooth"] = false;
            if (bool_prop(f, n, "flip_normals", false))
                warn(here(f, n), "serialized: 'flip_normals' is not read");
            closed = false;
        } else if (type == "sphere") {
            obj["type"] = "sphere";
            obj["radius"] = float_prop(f, n, "radius", 1);
            pugi::xml_node c = prop(n, "center");
            if (c) {
                used(c);
                std::vector<double> v;
                if (c.attribute("value"))
                    v = numbers(f, c, attr(f, c, "value"));
                else
                    for (const char* a : {"x", "y", "z"})
                        v.push_back(one_number(f, c, a));
                if (v.size() != 3) fail(here(f, c), "'center': expected three numbers");
                obj["center"] = vec_node({v[0], v[1], v[2]});
            }
        } else if (type == "rectangle") {
            // Mitsuba's: [-1, 1]^2 in the xy plane, facing +z.
            obj["type"] = "mesh";
            YAML::Node pos(YAML::NodeType::Sequence);
            for (Vector3 p : {Vector3(-1, -1, 0), Vector3(1, -1, 0), Vector3(1, 1, 0),
                              Vector3(-1, 1, 0)})
                pos.push_back(vec_node(p));
            obj["positions"] = pos;
            YAML::Node ind(YAML::NodeType::Sequence), q(YAML::NodeType::Sequence);
            q.SetStyle(YAML::EmitterStyle::Flow);
            for (int i : {0, 1, 2, 3}) q.push_back(i);
            ind.push_back(q);
            obj["indices"] = ind;
            YAML::Node uv(YAML::NodeType::Sequence);
            for (auto [u, v] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
                YAML::Node p(YAML::NodeType::Sequence);
                p.SetStyle(YAML::EmitterStyle::Flow);
                p.push_back(u), p.push_back(v);
                uv.push_back(p);
            }
            obj["uvs"] = uv;
            closed = false;
        } else if (type == "cube") {
            obj["type"] = "box";
        } else if (type == "disk") {
            obj["type"] = "disk";
            obj["radius"] = 1;
            local = rows({1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1});
            closed = false;
        } else if (type == "cylinder") {
            auto pt = [&](const char* key, Vector3 def) {
                pugi::xml_node p = prop(n, key);
                if (!p) return def;
                used(p);
                std::vector<double> v;
                if (p.attribute("value"))
                    v = numbers(f, p, attr(f, p, "value"));
                else
                    for (const char* a : {"x", "y", "z"})
                        v.push_back(one_number(f, p, a));
                if (v.size() != 3)
                    fail(here(f, p),
                         std::string("'") + key + "': expected three numbers");
                return Vector3(v[0], v[1], v[2]);
            };
            Vector3 p0 = pt("p0", {0, 0, 0}), p1 = pt("p1", {0, 0, 1});
            Vector3 axis = p1 - p0;
            double h = length(axis);
            if (!(h > 0)) fail(here(f, n), "cylinder: p0 and p1 coincide");
            axis = axis / h;
            // snell's cylinder stands on y from 0 to its height: a frame with y = axis.
            Vector3 a = std::abs(axis.x) < 0.9 ? Vector3(1, 0, 0) : Vector3(0, 1, 0);
            Vector3 x = normalize(cross(a, axis)), z = cross(x, axis);
            local = rows({x.x, axis.x, z.x, p0.x, x.y, axis.y, z.y, p0.y, x.z, axis.z,
                          z.z, p0.z, 0, 0, 0, 1});
            obj["type"] = "cylinder";
            obj["radius"] = float_prop(f, n, "radius", 1);
            obj["height"] = h;
            obj["capped"] = false;
            closed = false;
        } else if (type == "instance") {
            pugi::xml_node r = n.child("ref");
            std::string id = r ? attr(f, r, "id") : "";
            if (!groups_.count(id))
                fail(here(f, n), "instance: no shapegroup with id '" + id + "'");
            if (r) used(r);
            obj["type"] = "instance";
            obj["of"] = id;
            obj["transform"] = matrix_node(world);
            unused(f, n, "instance");
            out_.sources.add(list + std::to_string(into->size()), here(f, n));
            into->push_back(obj);
            return;
        } else if (type == "shapegroup") {
            std::string id = attr(f, n, "id");
            if (id.empty()) fail(here(f, n), "shapegroup: expected an id");
            YAML::Node children(YAML::NodeType::Sequence);
            for (pugi::xml_node c : n.children("shape")) {
                used(c);
                shape(f, c, &children, "definitions/" + id + "/children/");
            }
            YAML::Node g;
            g["type"] = "group";
            g["children"] = children;
            definitions_[id] = g;
            groups_.insert(id);
            return;
        } else {
            warn(here(f, n), "the shape '" + type + "' is not read");
            return;
        }
        // The material: a nested <bsdf>, a <ref> to one, or Mitsuba's default diffuse.
        YAML::Node mat;
        bool have = false;
        for (pugi::xml_node c : n.children()) {
            std::string t = c.name();
            if (t == "bsdf") {
                used(c);
                mat = bsdf(f, c), have = true;
            } else if (t == "ref" &&
                       std::string(c.attribute("name").as_string()) != "interior" &&
                       std::string(c.attribute("name").as_string()) != "exterior") {
                used(c);
                std::string id = attr(f, c, "id");
                if (!materials_.count(id))
                    fail(here(f, c), "no <bsdf> with id '" + id + "'");
                mat = YAML::Node(id), have = true;
            }
        }
        if (!have) {
            mat = YAML::Node(YAML::NodeType::Map);
            mat["type"] = "diffuse";
            mat["reflectance"] = 0.5;
        }
        if (pugi::xml_node e = n.child("emitter")) {
            used(e);
            std::string et = attr(f, e, "type");
            if (et != "area")
                fail(here(f, e), "a shape's emitter must be 'area', not '" + et + "'");
            YAML::Node m =
                mat.IsScalar() ? YAML::Clone(materials_[mat.Scalar()]) : YAML::Clone(mat);
            if (m["type"] && m["type"].Scalar() == "mix") {
                m = YAML::Node(YAML::NodeType::Map);
                m["type"] = "diffuse";
                m["reflectance"] = 0.5;
            }
            YAML::Node r = color_prop(f, e, "radiance", YAML::Node(1.0), false);
            m["emission"] = r;
            mat = m;
            unused(f, e, "emitter 'area'");
        }
        obj["material"] = mat;
        obj["transform"] = matrix_node(world * local);
        for (pugi::xml_node c : n.children()) {
            std::string t = c.name();
            std::string role = c.attribute("name").as_string();
            if (role != "interior" && role != "exterior") continue;
            used(c);
            std::string id;
            if (t == "ref") {
                id = attr(f, c, "id");
            } else if (t == "medium") {
                id = "medium" + std::to_string(media_.size());
                medium(f, c, id);
            }
            if (role == "exterior") {
                warn(here(f, c), "an exterior medium is read from the objects around it");
                continue;
            }
            if (!media_.count(id)) {
                warn(here(f, c), "the medium '" + id + "' is not defined; ignored");
            } else if (!closed && type != "obj" && type != "ply" &&
                       type != "serialized") {
                warn(here(f, c), type + ": not closed, so it cannot hold a medium");
            } else {
                obj["interior"] = id;
            }
        }
        unused(f, n, "shape '" + type + "'");
        out_.sources.add(list + std::to_string(into->size()), here(f, n));
        into->push_back(obj);
    }

    void unused(const XmlFile& f, const pugi::xml_node& n, const std::string& what) {
        for (pugi::xml_node c : n.children()) {
            if (c.type() != pugi::node_element) continue;
            if (used_.count(c.internal_object())) continue;
            std::string t = c.name();
            if (t == "bsdf" || t == "emitter" || t == "shape" || t == "ref" ||
                t == "medium")
                continue;
            warn(here(f, c), what + ": <" + t + " name=\"" +
                                 c.attribute("name").as_string() + "\"> is not read");
        }
    }

    // --- the result ---
    MitsubaSceneText finish(const XmlFile& f, const pugi::xml_node& scene) {
        YAML::Node root;
        root["version"] = 1;
        int w = 768, h = 576, spp = 4;
        std::string sampler, filter = "gaussian";
        double filter_radius = 2;
        YAML::Node cam, crop;
        Matrix4 cam_world = Matrix4::identity();
        if (sensor_) {
            const XmlFile& sf = *sensor_file_;
            std::string type = attr(sf, sensor_, "type");
            cam_world = to_world(sf, sensor_);
            if (pugi::xml_node film = sensor_.child("film")) {
                used(film);
                w = int_prop(sf, film, "width", 768, 0, 1 << 20);
                h = int_prop(sf, film, "height", 576, 0, 1 << 20);
                for (const char* k : {"file_format", "pixel_format", "component_format",
                                      "banner", "rfilter"})
                    string_prop(sf, film, k, "");
                if (pugi::xml_node rf = film.child("rfilter")) {
                    used(rf);
                    std::string t = attr(sf, rf, "type");
                    static const std::map<std::string, std::pair<std::string, double>>
                        kF = {{"box", {"box", 0.5}},
                              {"tent", {"triangle", 1}},
                              {"gaussian", {"gaussian", 2}},
                              {"mitchell", {"mitchell", 2}},
                              {"catmullrom", {"mitchell", 2}},
                              {"lanczos", {"blackman_harris", 3}}};
                    auto it = kF.find(t);
                    if (it == kF.end()) {
                        warn(here(sf, rf), "rfilter '" + t + "' is read as gaussian");
                    } else {
                        filter = it->second.first, filter_radius = it->second.second;
                    }
                    if (t == "gaussian")
                        filter_radius = 4 * float_prop(sf, rf, "stddev", 0.5);
                    if (t == "box" || t == "tent")
                        filter_radius = float_prop(sf, rf, "radius", filter_radius);
                }
                // Mitsuba's crop: the crop_width x crop_height pixels from the offset.
                if (prop(film, "crop_width") || prop(film, "crop_height") ||
                    prop(film, "crop_offset_x") || prop(film, "crop_offset_y")) {
                    int cx = int_prop(sf, film, "crop_offset_x", 0, -1, 1 << 20);
                    int cy = int_prop(sf, film, "crop_offset_y", 0, -1, 1 << 20);
                    int cw = int_prop(sf, film, "crop_width", w - cx, -1, 1 << 20);
                    int ch = int_prop(sf, film, "crop_height", h - cy, -1, 1 << 20);
                    crop = YAML::Node(YAML::NodeType::Sequence);
                    for (int v : {cx, cx + cw, cy, cy + ch}) crop.push_back(v);
                }
                unused(sf, film, "film");
            }
            if (w < 1 || h < 1)
                fail(here(sf, sensor_), "film: the size must be positive");
            if (pugi::xml_node s = sensor_.child("sampler")) {
                used(s);
                std::string t = attr(sf, s, "type");
                spp = int_prop(sf, s, "sample_count", 4, 0, 1 << 30);
                sampler = t == "independent"  ? "independent"
                          : t == "stratified" ? "stratified"
                                              : "sobol";
                float_prop(sf, s, "seed", 0);
                bool_prop(sf, s, "jitter", true);
                unused(sf, s, "sampler");
            }
            double aspect = double(w) / h;
            Matrix4 placed = mirror_ * cam_world;
            Vector3 eye = apply_point(placed, {0, 0, 0});
            Vector3 dir = normalize(apply_vector(placed, {0, 0, 1}));
            Vector3 up = normalize(apply_vector(placed, {0, 1, 0}));
            cam["position"] = vec_node(eye);
            cam["look_at"] = vec_node(eye + dir);
            cam["up"] = vec_node(up);
            if (type == "perspective" || type == "thinlens") {
                double fov = 0;
                std::string axis = string_prop(sf, sensor_, "fov_axis", "x");
                pugi::xml_node fl = prop(sensor_, "focal_length");
                if (fl || !prop(sensor_, "fov")) {
                    // Mitsuba's focal length (default 50 mm) is in 35 mm film units: the
                    // fov over the film's 36 x 24 mm diagonal.
                    double mm = 50;
                    if (fl) {
                        used(fl);
                        std::string v = attr(sf, fl, "value");
                        if (v.size() > 2 && v.substr(v.size() - 2) == "mm")
                            v = v.substr(0, v.size() - 2);
                        auto x = numbers(sf, fl, v);
                        if (x.size() != 1 || !(x[0] > 0))
                            fail(here(sf, fl), "focal_length: expected millimetres");
                        mm = x[0];
                    }
                    fov = 2 * std::atan(std::sqrt(36.0 * 36 + 24 * 24) / (2 * mm)) * 180 /
                          kPi;
                    axis = "diagonal";
                } else {
                    fov = float_prop(sf, sensor_, "fov", 40);
                }
                if (!(fov > 0 && fov < 180))
                    fail(here(sf, sensor_), "fov must be in (0, 180)");
                auto tan_half = [](double deg) { return std::tan(deg * kPi / 360); };
                double tx = tan_half(fov);  // the horizontal half-angle's tangent
                if (axis == "y")
                    tx = tan_half(fov) * aspect;
                else if (axis == "diagonal")
                    tx = tan_half(fov) * aspect / std::sqrt(1 + aspect * aspect);
                else if (axis == "smaller")
                    tx = aspect >= 1 ? tan_half(fov) * aspect : tan_half(fov);
                else if (axis == "larger")
                    tx = aspect >= 1 ? tan_half(fov) : tan_half(fov) * aspect;
                else if (axis != "x")
                    fail(here(sf, sensor_),
                         "fov_axis: expected x, y, diagonal, smaller or larger");
                cam["fov"] = 2 * std::atan(tx) * 180 / kPi;
                if (type == "thinlens") {
                    cam["aperture"] =
                        2 * float_prop(sf, sensor_, "aperture_radius", 0.03);
                    cam["focus_distance"] = float_prop(sf, sensor_, "focus_distance", 0);
                }
            } else if (type == "orthographic") {
                cam["projection"] = "orthographic";
                // Mitsuba's window is [-1, 1] in camera space, scaled by to_world.
                cam["view_width"] = 2 * length(apply_vector(cam_world, {1, 0, 0}));
            } else {
                warn(here(sf, sensor_),
                     "the sensor '" + type + "' is rendered as a perspective camera");
                cam["fov"] = 40;
            }
            for (const char* k :
                 {"near_clip", "far_clip", "shutter_open", "shutter_close",
                  "principal_point_offset_x", "principal_point_offset_y"})
                float_prop(sf, sensor_, k, 0);
            for (pugi::xml_node c : sensor_.children("ref")) {
                std::string id = attr(sf, c, "id");
                used(c);
                if (media_.count(id)) cam["medium"] = id;
            }
            for (pugi::xml_node c : sensor_.children("medium")) {
                used(c);
                medium(sf, c, "camera");
                if (media_.count("camera")) cam["medium"] = "camera";
            }
            unused(sf, sensor_, "sensor '" + type + "'");
        } else {
            warn(here(f, scene),
                 "the file has no <sensor>: a camera at the origin looking along +z");
            cam["position"] = vec_node({0, 0, 0});
            cam["look_at"] = vec_node({0, 0, 1});
            cam["fov"] = 39.597755;
        }
        YAML::Node image;
        image["width"] = w;
        image["height"] = h;
        if (crop.IsSequence()) image["crop_pixels"] = crop;  // checked by the loader
        root["image"] = image;
        root["camera"] = cam;
        YAML::Node r;
        std::string integ = integrator_.empty() ? "path" : integrator_;
        if (integ == "path" && !media_.empty()) integ = "volpath";
        r["integrator"] = integ;
        r["max_depth"] = integrator_.empty() ? 1000 : max_depth_;
        r["rr_depth"] = std::max(rr_depth_, 1);
        r["samples"] = std::max(spp, 1);
        if (!sampler.empty()) r["sampler"] = sampler;
        r["filter"] = filter;
        r["filter_radius"] = filter_radius;
        root["render"] = r;
        if (!materials_.empty()) {
            YAML::Node mats;
            for (const auto& [n, m] : materials_) mats[n] = m;
            root["materials"] = mats;
        }
        if (!media_.empty()) {
            YAML::Node md;
            for (const auto& [n, m] : media_) md[n] = m;
            root["media"] = md;
        }
        if (lights_.size() > 0) root["lights"] = lights_;
        if (definitions_.size() > 0) root["definitions"] = definitions_;
        if (objects_.size() == 0) fail(here(f, scene), "the scene has no shapes");
        root["objects"] = objects_;
        // `snell render` reads this same text, so a file and its conversion render alike.
        YAML::Emitter e;
        e << root;
        out_.yaml = std::string(e.c_str()) + "\n";
        return out_;
    }

    std::string top_, prefix_, base_dir_;
    std::vector<std::unique_ptr<XmlFile>> files_;
    std::map<std::string, std::string> defaults_;
    std::set<const void*> used_;
    MitsubaSceneText out_;
    pugi::xml_node sensor_;
    const XmlFile* sensor_file_ = nullptr;
    std::string integrator_;
    int max_depth_ = 1000, rr_depth_ = 5;
    Matrix4 mirror_ = Matrix4::identity();
    std::map<std::string, YAML::Node> materials_, textures_, media_;
    std::set<std::string> groups_;
    YAML::Node lights_{YAML::NodeType::Sequence};
    YAML::Node definitions_{YAML::NodeType::Map};
    YAML::Node objects_{YAML::NodeType::Sequence};
};

}  // namespace

bool is_mitsuba_path(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    return ext == ".xml";
}

MitsubaSceneText mitsuba_scene(const std::string& path, const std::string& file_prefix) {
    return Translator(path, file_prefix).run();
}

}  // namespace snell
