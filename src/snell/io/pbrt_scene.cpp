#include "snell/io/pbrt_scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "snell/image/image_io.h"
#include "snell/io/scene_error.h"
#include "snell/io/yaml_writer.h"
#include "snell/math/transform.h"
#include "snell/sampling/warp.h"
#include "snell/shading/dispersion.h"
#include "snell/shading/metals.h"
#include "snell/spectrum/color_space.h"
#include "snell/spectrum/spectrum.h"
#include "snell/util/float_file.h"

namespace snell {
namespace fs = std::filesystem;

using namespace yaml_writer;

namespace {

struct Token {
    std::string text;
    Loc loc;
    bool quoted = false;
};

// pbrt's tokens: [ and ], quoted strings (with \n \t \\ \" escapes), and runs of other
// characters; # starts a comment to the end of the line.
class Lexer {
  public:
    Lexer(std::string file, std::string text)
        : file_(std::move(file)), s_(std::move(text)) {}
    bool next(Token* t) {
        for (;;) {
            if (i_ >= s_.size()) return false;
            char c = s_[i_];
            if (c == '\n') {
                ++i_, ++line_, col_ = 1;
            } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
                ++i_, ++col_;
            } else if (c == '#') {
                while (i_ < s_.size() && s_[i_] != '\n') ++i_;
            } else {
                break;
            }
        }
        t->loc = {file_, line_, col_};
        t->quoted = false;
        t->text.clear();
        char c = s_[i_];
        if (c == '[' || c == ']') {
            t->text = c;
            ++i_, ++col_;
            return true;
        }
        if (c == '"') {
            ++i_, ++col_;
            for (;;) {
                if (i_ >= s_.size() || s_[i_] == '\n')
                    fail(t->loc, "a string that does not end on its line");
                char d = s_[i_++];
                ++col_;
                if (d == '"') break;
                if (d == '\\') {
                    if (i_ >= s_.size()) fail(t->loc, "a string that does not end");
                    char e = s_[i_++];
                    ++col_;
                    d = e == 'n' ? '\n' : e == 't' ? '\t' : e;
                }
                t->text += d;
            }
            t->quoted = true;
            return true;
        }
        while (i_ < s_.size()) {
            char d = s_[i_];
            if (d == ' ' || d == '\t' || d == '\n' || d == '\r' || d == '[' || d == ']' ||
                d == '"' || d == '#')
                break;
            t->text += d;
            ++i_, ++col_;
        }
        return true;
    }

  private:
    std::string file_, s_;
    size_t i_ = 0;
    int line_ = 1, col_ = 1;
};

struct Param {
    std::string type, name;
    Loc loc;
    std::vector<double> num;
    std::vector<std::string> str;
    bool used = false;
};

double parse_number(const Token& t) {
    const char* b = t.text.c_str();
    char* e = nullptr;
    double v = std::strtod(b, &e);
    if (t.quoted || e == b || *e != 0 || !std::isfinite(v))
        fail(t.loc, "expected a number, found '" + t.text + "'");
    return v;
}

class Params {
  public:
    std::vector<Param> list;

    Param* get(const std::string& name) {
        for (Param& p : list)
            if (p.name == name) {
                p.used = true;
                return &p;
            }
        return nullptr;
    }
    bool has(const std::string& name) const {
        for (const Param& p : list)
            if (p.name == name) return true;
        return false;
    }
    double number(const std::string& name, double def) {
        Param* p = get(name);
        if (!p) return def;
        if (p->num.size() != 1)
            fail(p->loc, "'" + name + "': expected one number, found " +
                             std::to_string(p->num.size()));
        return p->num[0];
    }
    // A whole number within +-2^30 (a number past int's range has no conversion): one
    // beyond is an error at the parameter, with the value as written; what is out of a
    // setting's own range is reported where it is read.
    int integer(const std::string& name, int def) {
        double v = number(name, def);
        if (!(std::abs(v) <= 1073741824.0)) {
            std::ostringstream text;
            text << v;
            fail(get(name)->loc,
                 "'" + name + "': " + text.str() +
                     " is beyond the whole numbers snell reads (|n| <= 2^30)");
        }
        return static_cast<int>(v);
    }
    std::string string(const std::string& name, const std::string& def) {
        Param* p = get(name);
        if (!p) return def;
        if (p->str.size() != 1) fail(p->loc, "'" + name + "': expected one string");
        return p->str[0];
    }
    bool boolean(const std::string& name, bool def) {
        Param* p = get(name);
        if (!p) return def;
        if (p->str.size() != 1 || (p->str[0] != "true" && p->str[0] != "false"))
            fail(p->loc, "'" + name + "': expected true or false");
        return p->str[0] == "true";
    }
    std::vector<double> numbers(const std::string& name, size_t multiple) {
        Param* p = get(name);
        if (!p) return {};
        if (p->num.empty() || p->num.size() % multiple != 0)
            fail(p->loc, "'" + name + "': expected a multiple of " +
                             std::to_string(multiple) + " numbers, found " +
                             std::to_string(p->num.size()));
        return p->num;
    }
};

// --- matrices ---

// pbrt-v4's RoughnessToAlpha (remaproughness): alpha = sqrt(roughness).
double alpha_of(double r, bool remap) { return remap ? std::sqrt(std::max(r, 0.0)) : r; }

struct GraphicsState {
    Matrix4 ctm[2] = {Matrix4::identity(), Matrix4::identity()};
    int active = 3;       // bit 0: the start transform, bit 1: the end transform
    YAML::Node material;  // inline snell material, or a scalar naming one
    bool area = false;
    YAML::Node area_emission;
    std::string area_spectrum;  // a named spectrum the area light's emission has
    bool area_two_sided = false;
    bool reverse = false;
    std::string interior, exterior;
    // Attribute "shape" / "light" / "material" / "medium" / "texture": parameters every
    // later directive of that kind takes unless it gives its own (pbrt-v4's
    // shapeAttributes and the others), saved and restored with the rest.
    std::map<std::string, std::vector<Param>> attributes;
};

class Translator {
  public:
    Translator(const std::string& path, std::string prefix)
        : top_(path), prefix_(std::move(prefix)) {
        base_dir_ = fs::path(path).parent_path().string();
        gs_.material = YAML::Node(YAML::NodeType::Map);
        gs_.material["type"] = "diffuse";
        gs_.material["reflectance"] = 0.5;  // pbrt-v4's default material
        objects_ = &objects_root_;
        out_.sources.file = path;
        // The image and render settings: the file's, not the part before them.
        out_.sources.add("image", {path, 0, 0});
        out_.sources.add("render", {path, 0, 0});
    }

    PbrtSceneText run() {
        open(top_, Loc{top_, 0, 0}, 0);
        Token t;
        while (next(&t)) directive(t);
        if (!world_begun_) start_world();
        return finish();
    }

  private:
    // --- tokens across Include ---
    struct Open {
        Lexer lexer;
        std::string path;
    };
    void open(const std::string& path, const Loc& from, int depth) {
        if (depth > kMaxIncludeDepth) fail(from, "Includes nest deeper than 32 files");
        std::ifstream in(path, std::ios::binary);
        if (!in) fail(from, "cannot read '" + path + "'");
        std::stringstream ss;
        ss << in.rdbuf();
        files_.push_back(std::make_unique<Open>(Open{Lexer(path, ss.str()), path}));
    }
    bool next(Token* t) {
        if (peeked_) {
            *t = peek_;
            peeked_ = false;
            return true;
        }
        while (!files_.empty()) {
            if (files_.back()->lexer.next(t)) return true;
            files_.pop_back();
        }
        return false;
    }
    bool peek(Token* t) {
        if (!peeked_) {
            if (!next(&peek_)) return false;
            peeked_ = true;
        }
        *t = peek_;
        return true;
    }
    Token expect_string(const Token& after, const std::string& what) {
        Token t;
        if (!next(&t) || !t.quoted)
            fail(t.loc.file.empty() ? after.loc : t.loc,
                 after.text + ": expected " + what + " (a quoted string)");
        return t;
    }
    double expect_number(const Token& after) {
        Token t;
        if (!next(&t)) fail(after.loc, after.text + ": expected a number");
        return parse_number(t);
    }
    std::vector<double> numbers(const Token& after, int n) {
        std::vector<double> v;
        Token t;
        bool bracket = peek(&t) && t.text == "[" && !t.quoted;
        if (bracket) next(&t);
        for (int i = 0; i < n; ++i) v.push_back(expect_number(after));
        if (bracket && (!next(&t) || t.text != "]"))
            fail(t.loc,
                 after.text + ": expected ']' after " + std::to_string(n) + " numbers");
        return v;
    }
    // The parameter list after a directive: "type name" value, ...
    // A directive's parameters, then the shared ones of its Attribute target that it
    // does not give itself.
    Params params(const std::string& target) {
        Params ps = params();
        if (auto it = gs_.attributes.find(target); it != gs_.attributes.end())
            for (const Param& p : it->second)
                if (!ps.has(p.name)) ps.list.push_back(p);
        return ps;
    }

    Params params() {
        Params ps;
        Token t;
        while (peek(&t) && t.quoted) {
            next(&t);
            std::istringstream decl(t.text);
            Param p;
            p.loc = t.loc;
            if (!(decl >> p.type >> p.name) || !(decl >> std::ws).eof())
                fail(t.loc, "expected a parameter declaration \"type name\", found \"" +
                                t.text + "\"");
            static const std::set<std::string> kTypes = {
                "integer",  "float",     "point2", "vector2", "point3", "vector3",
                "normal",   "normal3",   "point",  "vector",  "color",  "rgb",
                "spectrum", "blackbody", "bool",   "string",  "texture"};
            if (!kTypes.count(p.type))
                fail(t.loc, "unknown parameter type '" + p.type + "'");
            Token v;
            if (!next(&v)) fail(t.loc, "the parameter '" + p.name + "' has no value");
            auto add = [&](const Token& x) {
                bool text = p.type == "string" || p.type == "texture" ||
                            p.type == "bool" || (p.type == "spectrum" && x.quoted);
                if (text) {
                    if (p.type != "bool" && !x.quoted)
                        fail(x.loc, "'" + p.name + "': expected a quoted string");
                    p.str.push_back(x.text);
                } else {
                    p.num.push_back(parse_number(x));
                }
            };
            if (v.text == "[" && !v.quoted) {
                for (;;) {
                    Token x;
                    if (!next(&x)) fail(v.loc, "'[' without ']'");
                    if (x.text == "]" && !x.quoted) break;
                    add(x);
                }
            } else {
                add(v);
            }
            if (p.type == "spectrum" && p.str.size() == 1) read_spectrum_file(&p);
            ps.list.push_back(std::move(p));
        }
        return ps;
    }

    // pbrt-v4 reads a spectrum given by a string that is no named spectrum as a file of
    // wavelength-value pairs ('#' to the end of a line a comment), relative to the
    // scene's folder: its numbers replace the name, as if written inline.
    void read_spectrum_file(Param* p) {
        const std::string& name = p->str[0];
        fs::path f =
            fs::path(name).is_absolute() ? fs::path(name) : fs::path(base_dir_) / name;
        std::error_code ec;
        if (!fs::is_regular_file(f, ec)) return;  // a named spectrum (or none at all)
        constexpr uintmax_t kMaxBytes = uintmax_t(1) << 24;
        if (fs::file_size(f, ec) > kMaxBytes)
            fail(p->loc, "the spectrum file '" + name + "' is larger than 16 MB");
        std::vector<double> v;
        int line = 0;
        if (std::string why = read_float_file(f.string(), kMaxBytes, &v, &line);
            !why.empty())
            fail(line > 0 ? Loc{f.string(), line, 0} : p->loc,
                 "the spectrum file '" + name + "': " + why);
        if (v.size() < 4 || v.size() % 2)
            fail(p->loc, "the spectrum file '" + name +
                             "': expected wavelength-value pairs, found " +
                             std::to_string(v.size()) + " numbers");
        for (size_t i = 2; i < v.size(); i += 2)
            if (!(v[i] > v[i - 2]))
                fail(p->loc,
                     "the spectrum file '" + name + "': the wavelengths must increase");
        p->num = std::move(v);
        p->str.clear();
    }
    void warn(const Loc& l, const std::string& msg) {
        out_.warnings.push_back(where(l) + ": warning: " + msg);
    }
    void unused(Params& ps, const std::string& what) {
        for (const Param& p : ps.list)
            if (!p.used)
                warn(p.loc, what + ": the parameter '" + p.name + "' is ignored");
    }

    // --- transforms ---
    void apply(const Matrix4& m) {
        for (int i = 0; i < 2; ++i)
            if (gs_.active & (1 << i)) gs_.ctm[i] = gs_.ctm[i] * m;
    }
    void set(const Matrix4& m) {
        for (int i = 0; i < 2; ++i)
            if (gs_.active & (1 << i)) gs_.ctm[i] = m;
    }
    static Matrix4 look_at(const Vector3& eye, const Vector3& at, const Vector3& up,
                           const Loc& loc) {
        // pbrt-v4's LookAt: the world-from-camera's columns are right, up, dir, eye;
        // the transform is its inverse.
        Vector3 dir = at - eye;
        if (!(length(dir) > 0)) fail(loc, "LookAt: the eye is the point looked at");
        dir = normalize(dir);
        Vector3 right = cross(normalize(up), dir);
        if (!(length(right) > 0))
            fail(loc, "LookAt: up is parallel to the view direction");
        right = normalize(right);
        Vector3 nup = cross(dir, right);
        Matrix4 c = rows({right.x, nup.x, dir.x, eye.x, right.y, nup.y, dir.y, eye.y,
                          right.z, nup.z, dir.z, eye.z, 0, 0, 0, 1});
        auto inv = c.inverse();
        if (!inv) fail(loc, "LookAt: the view is degenerate");
        return *inv;
    }

    // --- directives ---
    void directive(const Token& t) {
        if (t.quoted)
            fail(t.loc, "expected a directive, found the string \"" + t.text + "\"");
        const std::string& d = t.text;
        if (d == "Translate") {
            auto v = numbers(t, 3);
            apply(rows({1, 0, 0, v[0], 0, 1, 0, v[1], 0, 0, 1, v[2], 0, 0, 0, 1}));
        } else if (d == "Scale") {
            auto v = numbers(t, 3);
            if (v[0] == 0 || v[1] == 0 || v[2] == 0) fail(t.loc, "Scale: a zero factor");
            apply(rows({v[0], 0, 0, 0, 0, v[1], 0, 0, 0, 0, v[2], 0, 0, 0, 0, 1}));
        } else if (d == "Rotate") {
            auto v = numbers(t, 4);
            Vector3 axis(v[1], v[2], v[3]);
            if (!(length(axis) > 0)) fail(t.loc, "Rotate: the axis is the zero vector");
            apply(Transform::rotate(v[0], axis).matrix());
        } else if (d == "LookAt") {
            auto v = numbers(t, 9);
            apply(look_at({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]},
                          t.loc));
        } else if (d == "Identity") {
            set(Matrix4::identity());
        } else if (d == "Transform" || d == "ConcatTransform") {
            auto v = numbers(t, 16);
            // pbrt lists the matrix column by column (its transpose, row-major).
            Matrix4 m;
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j) m.m[j][i] = v[i * 4 + j];
            if (!m.inverse()) fail(t.loc, d + ": the matrix is singular");
            if (d == "Transform")
                set(m);
            else
                apply(m);
        } else if (d == "CoordinateSystem") {
            Token n = expect_string(t, "a name");
            named_cs_[n.text] = {gs_.ctm[0], gs_.ctm[1]};
        } else if (d == "CoordSysTransform") {
            Token n = expect_string(t, "a name");
            auto it = named_cs_.find(n.text);
            if (it == named_cs_.end()) {
                warn(n.loc,
                     "CoordSysTransform: no coordinate system named '" + n.text + "'");
            } else {
                for (int i = 0; i < 2; ++i)
                    if (gs_.active & (1 << i)) gs_.ctm[i] = it->second[i];
            }
        } else if (d == "ActiveTransform") {
            Token w;
            if (!next(&w))
                fail(t.loc, "ActiveTransform: expected StartTime, EndTime or All");
            gs_.active = w.text == "StartTime" ? 1
                         : w.text == "EndTime" ? 2
                         : w.text == "All"     ? 3
                                               : -1;
            if (gs_.active < 0)
                fail(w.loc,
                     "ActiveTransform: expected StartTime, EndTime or All, found '" +
                         w.text + "'");
        } else if (d == "TransformTimes") {
            auto v = numbers(t, 2);
            times_[0] = v[0], times_[1] = v[1];
        } else if (d == "ReverseOrientation") {
            gs_.reverse = !gs_.reverse;
        } else if (d == "AttributeBegin" || d == "TransformBegin") {
            stack_.push_back({gs_, d == "TransformBegin"});
        } else if (d == "AttributeEnd" || d == "TransformEnd") {
            if (stack_.empty() || (in_object_ && stack_.size() <= object_depth_))
                fail(t.loc, d + " without a matching begin");
            auto [saved, transform_only] = stack_.back();
            stack_.pop_back();
            if (transform_only) {
                gs_.ctm[0] = saved.ctm[0], gs_.ctm[1] = saved.ctm[1];
                gs_.active = saved.active;
            } else {
                gs_ = saved;
            }
        } else if (d == "Attribute") {
            Token target = expect_string(t, "a target");
            if (target.text != "shape" && target.text != "light" &&
                target.text != "material" && target.text != "medium" &&
                target.text != "texture")
                fail(target.loc, "Attribute: unknown target '" + target.text +
                                     "' (shape, light, material, medium or texture)");
            Params ps = params();
            auto& shared = gs_.attributes[target.text];
            for (Param& p : ps.list) {
                // A later Attribute replaces a parameter of the same name.
                std::erase_if(shared, [&](const Param& q) { return q.name == p.name; });
                p.used = true;  // a shared value need not fit every directive
                shared.push_back(p);
            }
        } else if (d == "Option") {
            Params ps = params();
            for (const Param& p : ps.list)
                warn(p.loc, "Option '" + p.name + "' is not read");
        } else if (d == "ColorSpace") {
            Token n = expect_string(t, "a colour space");
            if (n.text != "srgb")
                warn(n.loc,
                     "ColorSpace '" + n.text + "': snell reads RGB values as sRGB");
        } else if (d == "Camera") {
            camera_type_ = expect_string(t, "a camera type");
            out_.sources.add("camera", camera_type_.loc);
            camera_params_ = params();
            camera_from_world_ = gs_.ctm[0];
            have_camera_ = true;
            auto inv0 = gs_.ctm[0].inverse(), inv1 = gs_.ctm[1].inverse();
            if (!inv0 || !inv1)
                fail(camera_type_.loc, "Camera: the current transform is singular");
            named_cs_["camera"] = {*inv0, *inv1};
            camera_medium_ = gs_.exterior;
        } else if (d == "Film") {
            Token ft = expect_string(t, "a film type");
            film_type_ = ft.text;
            film_loc_ = ft.loc;
            out_.sources.parts["image"] = ft.loc;  // the crop, the size
            film_params_ = params();
        } else if (d == "Sampler") {
            sampler_type_ = expect_string(t, "a sampler type").text;
            sampler_params_ = params();
        } else if (d == "Integrator") {
            integrator_type_ = expect_string(t, "an integrator type").text;
            integrator_params_ = params();
        } else if (d == "PixelFilter") {
            filter_type_ = expect_string(t, "a filter type").text;
            filter_params_ = params();
        } else if (d == "Accelerator") {
            expect_string(t, "an accelerator type");
            params();  // snell chooses its own
        } else if (d == "WorldBegin") {
            start_world();
        } else if (d == "WorldEnd") {
            // pbrt-v3's; pbrt-v4 ends the world at the end of the file.
        } else if (d == "Include" || d == "Import") {
            Token f = expect_string(t, "a file name");
            fs::path p = fs::path(f.text).is_absolute() ? fs::path(f.text)
                                                        : fs::path(base_dir_) / f.text;
            open(p.string(), f.loc, static_cast<int>(files_.size()));
        } else if (d == "MakeNamedMaterial") {
            Token n = expect_string(t, "a material name");
            if (n.text.empty()) fail(n.loc, "MakeNamedMaterial: the name is empty");
            Params ps = params("material");
            Param* type = ps.get("type");
            if (!type || type->str.size() != 1)
                fail(n.loc, "MakeNamedMaterial: expected a \"string type\" parameter");
            materials_[n.text] = material(type->str[0], ps, n.loc);
            out_.sources.add("materials/" + safe_name(n.text), n.loc);
            material_names_.insert(n.text);
        } else if (d == "Material") {
            Token type = expect_string(t, "a material type");
            Params ps = params("material");
            gs_.material = material(type.text, ps, type.loc);
        } else if (d == "NamedMaterial") {
            Token n = expect_string(t, "a material name");
            if (!materials_.count(n.text) || n.text.empty())
                fail(n.loc, "NamedMaterial: no material named '" + n.text + "'");
            gs_.material = YAML::Node(safe_name(n.text));
        } else if (d == "Texture") {
            Token n = expect_string(t, "a texture name");
            Token kind = expect_string(t, "\"spectrum\" or \"float\"");
            Token cls = expect_string(t, "a texture class");
            Params ps = params("texture");
            textures_[n.text] = texture(cls.text, ps, cls.loc);
        } else if (d == "LightSource") {
            Token type = expect_string(t, "a light type");
            Params ps = params("light");
            light(type.text, ps, type.loc);
        } else if (d == "AreaLightSource") {
            Token type = expect_string(t, "an area light type");
            Params ps = params("light");
            if (type.text != "diffuse")
                fail(type.loc, "AreaLightSource: unknown type '" + type.text +
                                   "' (pbrt-v4 has 'diffuse')");
            double scale = ps.number("scale", 1);
            gs_.area = true;
            // A blackbody or CIE illuminant stays a spectrum (snell's emission_spectrum,
            // at luminance 1 as pbrt-v4 normalizes it); anything else becomes RGB.
            gs_.area_spectrum.clear();
            if (Param* l = ps.get("L");
                l && l->type == "blackbody" && l->num.size() == 1) {
                gs_.area_spectrum = "blackbody " + std::to_string(l->num[0]);
            } else if (l && l->type == "spectrum" && l->str.size() == 1 &&
                       l->str[0].rfind("stdillum-", 0) == 0) {
                std::string error;
                if (named_light_spectrum(l->str[0].substr(9), &error))
                    gs_.area_spectrum = l->str[0].substr(9);
            }
            if (Param* l = ps.get("L"))
                l->used = gs_.area_spectrum.empty() ? false : true;
            gs_.area_emission = gs_.area_spectrum.empty()
                                    ? emitted(ps, "L", Color(1), scale, type.loc)
                                    : YAML::Node(scale);
            gs_.area_two_sided = ps.boolean("twosided", false);
            if (ps.has("filename"))
                warn(type.loc, "AreaLightSource: 'filename' (an image) is not read");
            if (ps.has("power"))
                warn(type.loc, "AreaLightSource: 'power' is not read; 'L' is used");
            unused(ps, "AreaLightSource");
        } else if (d == "Shape") {
            Token type = expect_string(t, "a shape type");
            Params ps = params("shape");
            shape(type.text, ps, type.loc);
        } else if (d == "ObjectBegin") {
            Token n = expect_string(t, "an object name");
            if (in_object_) fail(n.loc, "ObjectBegin inside another ObjectBegin");
            stack_.push_back({gs_, false});
            object_depth_ = stack_.size();
            in_object_ = true;
            object_name_ = n.text;
            definition_ = YAML::Node(YAML::NodeType::Sequence);
            objects_ = &definition_;
        } else if (d == "ObjectEnd") {
            if (!in_object_) fail(t.loc, "ObjectEnd without ObjectBegin");
            if (stack_.size() != object_depth_)
                fail(t.loc, "ObjectEnd inside an AttributeBegin of its object");
            in_object_ = false;
            YAML::Node group;
            group["type"] = "group";
            group["children"] = definition_;
            definitions_[safe_name(object_name_)] = group;
            defined_.insert(object_name_);
            objects_ = &objects_root_;
            gs_ = stack_.back().first;
            stack_.pop_back();
        } else if (d == "ObjectInstance") {
            Token n = expect_string(t, "an object name");
            if (!defined_.count(n.text))
                fail(n.loc, "ObjectInstance: no object named '" + n.text + "'");
            YAML::Node inst;
            inst["type"] = "instance";
            inst["of"] = safe_name(n.text);
            place(inst);
            add_object(inst, n.loc);
        } else if (d == "MakeNamedMedium") {
            Token n = expect_string(t, "a medium name");
            Params ps = params("medium");
            medium(n.text, ps, n.loc);
        } else if (d == "MediumInterface") {
            Token a = expect_string(t, "the interior medium's name");
            Token b;
            std::string exterior = a.text;
            if (peek(&b) && b.quoted) {
                next(&b);
                exterior = b.text;
            }
            gs_.interior = a.text;
            gs_.exterior = exterior;
        } else {
            fail(t.loc, "unknown directive '" + d + "'");
        }
    }

    static std::string safe_name(const std::string& n) { return n.empty() ? "_" : n; }

    // --- the world ---
    void start_world() {
        world_begun_ = true;
        // The mirror that makes snell's right-handed view pbrt's (see the header).
        // Checked invertible when the Camera directive was read (identity without one).
        Matrix4 world_from_camera = *camera_from_world_.inverse();
        bool mirror = det3(world_from_camera) > 0;
        // pbrt-v4's equirectangular panorama turns left as its image runs right, the
        // mirror image of snell's (whose images are its environment maps' as seen from
        // inside): the world is mirrored the other way round for it.
        if (camera_type_.text == "spherical" &&
            camera_params_.string("mapping", "equalarea") == "equirectangular")
            mirror = !mirror;
        mirror_ = mirror ? mirror_x() : Matrix4::identity();
        gs_.ctm[0] = gs_.ctm[1] = Matrix4::identity();
        named_cs_["world"] = {Matrix4::identity(), Matrix4::identity()};
    }

    // The object's transform (and its end, where it moves), mirrored.
    void place(YAML::Node& obj) {
        Matrix4 a = in_object_ ? gs_.ctm[0] : mirror_ * gs_.ctm[0];
        Matrix4 b = in_object_ ? gs_.ctm[1] : mirror_ * gs_.ctm[1];
        obj["transform"] = matrix_node(a);
        if (!(a == b)) obj["transform_end"] = matrix_node(b);
    }

    YAML::Node current_material() {
        if (!gs_.area) return gs_.material;
        YAML::Node m = gs_.material.IsScalar()
                           ? YAML::Clone(materials_[gs_.material.Scalar()])
                           : YAML::Clone(gs_.material);
        if (m["type"] && m["type"].Scalar() == "mix") {
            // An emitter's surface: the first of the mix, as snell emits per material.
            m = YAML::Node(YAML::NodeType::Map);
            m["type"] = "diffuse";
            m["reflectance"] = 0.5;
        }
        m["emission"] = gs_.area_emission;
        if (!gs_.area_spectrum.empty()) m["emission_spectrum"] = gs_.area_spectrum;
        if (gs_.area_two_sided) m["two_sided"] = true;
        return m;
    }

    // A quadric's "float phimax" in degrees, clamped to [0, 360] as pbrt-v4 does.
    double phi_max(Params& ps, const Loc& loc, const std::string& shape) {
        double phi = std::clamp(ps.number("phimax", 360), 0.0, 360.0);
        if (!(phi > 0)) fail(loc, shape + ": phimax 0 keeps nothing of the " + shape);
        return phi;
    }

    // An object, where the YAML will hold it: the scene's list or the open
    // ObjectBegin's definition.
    void add_object(const YAML::Node& obj, const Loc& loc) {
        std::string list = objects_ == &objects_root_
                               ? std::string("objects/")
                               : "definitions/" + safe_name(object_name_) + "/children/";
        out_.sources.add(list + std::to_string(objects_->size()), loc);
        objects_->push_back(obj);
    }

    void shape(const std::string& type, Params& ps, const Loc& loc) {
        if (!world_begun_) start_world();
        YAML::Node obj;
        // pbrt-v4's alpha: a float or a float texture; below 1 a stochastic cut-out.
        bool has_alpha = ps.has("alpha");
        YAML::Node alpha = has_alpha ? float_value(ps, "alpha", 1) : YAML::Node();
        bool closed = false;
        Matrix4 local = Matrix4::identity();
        if (type == "sphere") {
            obj["type"] = "sphere";
            double r = ps.number("radius", 1);
            obj["radius"] = r;
            // A partial sphere: pbrt's z is snell's y after the turn below.
            double z0 = std::clamp(ps.number("zmin", -r), -r, r),
                   z1 = std::clamp(ps.number("zmax", r), -r, r);
            if (z1 < z0) std::swap(z0, z1);
            if (!(z1 > z0)) fail(loc, "sphere: zmin and zmax keep nothing of the sphere");
            double phi = phi_max(ps, loc, "sphere");
            if (z0 > -r) obj["y_min"] = z0;
            if (z1 < r) obj["y_max"] = z1;
            if (phi < 360) obj["phi_max"] = phi;
            closed = z0 == -r && z1 == r && phi >= 360;
            // pbrt's (u, v) run about z (phi from +x toward +y, v from the -z pole);
            // snell's about y: turned as the disk and cylinder are, they agree.
            local = rows({1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1});
        } else if (type == "disk") {
            // pbrt's disk: in the xy plane at z = height, facing +z; snell's faces +y.
            obj["type"] = "disk";
            obj["v"] = "pbrt";  // v from 0 at the rim to 1 at the inner radius
            obj["radius"] = ps.number("radius", 1);
            double h = ps.number("height", 0);
            double inner = ps.number("innerradius", 0);
            if (inner < 0 || !(inner < obj["radius"].as<double>()))
                fail(loc, "disk: innerradius must be at least 0 and below the radius");
            if (inner > 0) obj["inner_radius"] = inner;
            if (double phi = phi_max(ps, loc, "disk"); phi < 360) obj["phi_max"] = phi;
            local = rows({1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, h, 0, 0, 0, 1});
        } else if (type == "cylinder") {
            // pbrt's: about z from zmin to zmax, open; snell's: about y from 0.
            double r = ps.number("radius", 1), z0 = ps.number("zmin", -1),
                   z1 = ps.number("zmax", 1);
            if (z1 < z0) std::swap(z0, z1);
            if (!(z1 > z0)) fail(loc, "cylinder: zmin and zmax are equal");
            obj["type"] = "cylinder";
            if (double phi = phi_max(ps, loc, "cylinder"); phi < 360)
                obj["phi_max"] = phi;
            obj["radius"] = r;
            obj["height"] = z1 - z0;
            obj["capped"] = false;
            local = rows({1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, z0, 0, 0, 0, 1});
        } else if (type == "trianglemesh" || type == "bilinearmesh" ||
                   type == "loopsubdiv") {
            obj = inline_mesh(type, ps, loc, &closed);
        } else if (type == "plymesh") {
            std::string f = ps.string("filename", "");
            if (f.empty()) fail(loc, "plymesh: expected a \"string filename\"");
            if (ps.has("displacement"))
                ps.get("displacement"), warn(loc, "plymesh: displacement is not read");
            obj["type"] = "mesh";
            obj["file"] = file_name(f);
            obj["corner_uvs"] = pbrt_corner_uvs();  // where the file has no uvs
            closed = true;  // snell checks; only closed meshes may hold media
            if (gs_.reverse)
                warn(loc, "plymesh: ReverseOrientation is not applied to PLY files");
        } else {
            warn(loc, "Shape '" + type +
                          "' is not read (snell reads sphere, disk, cylinder, "
                          "trianglemesh, bilinearmesh, loopsubdiv, plymesh)");
            return;
        }
        unused(ps, type);
        YAML::Node m = current_material();
        if (has_alpha && !(alpha.IsScalar() && alpha.as<double>() >= 1)) {
            if (gs_.area) {
                warn(loc, type + ": an area light is not cut out; 'alpha' is ignored");
            } else {
                // A copy with the cut-out (yaml-cpp's assignment would write through
                // into the graphics state's material).
                YAML::Node cut =
                    m.IsScalar() ? YAML::Clone(materials_[m.Scalar()]) : YAML::Clone(m);
                cut["alpha"] = alpha;
                obj["material"] = cut;
            }
        }
        if (!obj["material"]) obj["material"] = m;
        Matrix4 a = (in_object_ ? gs_.ctm[0] : mirror_ * gs_.ctm[0]) * local;
        Matrix4 b = (in_object_ ? gs_.ctm[1] : mirror_ * gs_.ctm[1]) * local;
        obj["transform"] = matrix_node(a);
        if (!(a == b)) obj["transform_end"] = matrix_node(b);
        if (!gs_.interior.empty() && gs_.interior != gs_.exterior && !closed)
            warn(loc, type + ": not closed, so it cannot hold the medium '" +
                          gs_.interior + "'");
        if (!gs_.interior.empty() && gs_.interior != gs_.exterior && closed) {
            if (!media_.count(gs_.interior))
                warn(loc, "the medium '" + gs_.interior + "' is not defined; ignored");
            else
                obj["interior"] = gs_.interior;
        }
        add_object(obj, loc);
    }

    static YAML::Node pbrt_corner_uvs() {
        YAML::Node c(YAML::NodeType::Sequence);
        c.SetStyle(YAML::EmitterStyle::Flow);
        c.push_back(vec2_node(0, 0)), c.push_back(vec2_node(1, 0)),
            c.push_back(vec2_node(1, 1));
        return c;
    }

    YAML::Node inline_mesh(const std::string& type, Params& ps, const Loc& loc,
                           bool* closed) {
        std::vector<double> P = ps.numbers("P", 3);
        if (P.empty()) fail(loc, type + ": expected \"point3 P\"");
        size_t nv = P.size() / 3;
        std::vector<double> idx = ps.numbers("indices", type == "bilinearmesh" ? 4 : 3);
        if (idx.empty()) {
            if (type == "trianglemesh" && nv == 3)
                idx = {0, 1, 2};
            else if (type == "bilinearmesh" && nv == 4)
                idx = {0, 1, 2, 3};
            else
                fail(loc, type + ": expected \"integer indices\"");
        }
        for (double i : idx)
            if (!(i >= 0 && i < static_cast<double>(nv)) || i != std::floor(i))
                fail(loc, type + ": the index " + std::to_string(i) +
                              " is not a vertex (" + std::to_string(nv) + " vertices)");
        // pbrt-v4's uvs where a mesh gives none: each bilinear patch its own (0,0),
        // (1,0), (0,1), (1,1) (its vertices copied per patch), each triangle (0,0),
        // (1,0), (1,1).
        std::vector<double> uv = ps.numbers("uv", 2);
        if (uv.empty()) uv = ps.numbers("st", 2);
        std::vector<double> N = ps.numbers("N", 3);
        if (type == "bilinearmesh" && uv.empty()) {
            std::vector<double> P2, N2, idx2;
            for (size_t q = 0; q + 3 < idx.size(); q += 4)
                for (int k = 0; k < 4; ++k) {
                    size_t v = size_t(idx[q + k]);
                    for (int a = 0; a < 3; ++a) {
                        P2.push_back(P[3 * v + a]);
                        if (N.size() == P.size()) N2.push_back(N[3 * v + a]);
                    }
                    uv.push_back(k & 1), uv.push_back(k >> 1);
                    idx2.push_back(double(idx2.size()));
                }
            P = std::move(P2), idx = std::move(idx2), nv = P.size() / 3;
            if (!N2.empty()) N = std::move(N2);
        }
        std::vector<std::array<int, 3>> tris;
        if (type == "bilinearmesh") {
            // pbrt's bilinear patch (p00, p10, p01, p11) split into two triangles: exact
            // for a planar quad.
            for (size_t q = 0; q + 3 < idx.size(); q += 4) {
                int a = int(idx[q]), b = int(idx[q + 1]), c = int(idx[q + 2]),
                    d = int(idx[q + 3]);
                tris.push_back({a, b, d});
                tris.push_back({a, d, c});
            }
        } else {
            for (size_t k = 0; k + 2 < idx.size(); k += 3)
                tris.push_back({int(idx[k]), int(idx[k + 1]), int(idx[k + 2])});
        }
        YAML::Node obj;
        obj["type"] = "mesh";
        if (type == "loopsubdiv") {  // snell's Loop subdivision, pbrt-v4's 3 levels
            double levels = ps.number("levels", 3);
            if (!(levels >= 0 && levels <= 10) || levels != std::floor(levels))
                fail(loc, "loopsubdiv: 'levels' must be a whole number in [0, 10]");
            obj["subdivide"] = int(levels);
        }
        YAML::Node pos(YAML::NodeType::Sequence);
        for (size_t i = 0; i < nv; ++i)
            pos.push_back(vec_node({P[3 * i], P[3 * i + 1], P[3 * i + 2]}));
        obj["positions"] = pos;
        YAML::Node ind(YAML::NodeType::Sequence);
        for (auto f : tris) {
            // pbrt flips the normal of a reversed shape; snell's follows the winding.
            if (gs_.reverse) std::swap(f[1], f[2]);
            YAML::Node tri(YAML::NodeType::Sequence);
            tri.SetStyle(YAML::EmitterStyle::Flow);
            tri.push_back(f[0]), tri.push_back(f[1]), tri.push_back(f[2]);
            ind.push_back(tri);
        }
        obj["indices"] = ind;
        if (!N.empty()) {
            if (N.size() != P.size())
                fail(loc, type + ": \"normal N\" has not one normal per vertex");
            YAML::Node nn(YAML::NodeType::Sequence);
            for (size_t i = 0; i < nv; ++i) {
                double s = gs_.reverse ? -1 : 1;
                nn.push_back(
                    vec_node({s * N[3 * i], s * N[3 * i + 1], s * N[3 * i + 2]}));
            }
            obj["normals"] = nn;
        }
        if (uv.empty()) obj["corner_uvs"] = pbrt_corner_uvs();
        if (!uv.empty()) {
            if (uv.size() / 2 != nv)
                fail(loc, type + ": \"point2 uv\" has not one per vertex");
            YAML::Node u(YAML::NodeType::Sequence);
            for (size_t i = 0; i < nv; ++i) {
                YAML::Node p(YAML::NodeType::Sequence);
                p.SetStyle(YAML::EmitterStyle::Flow);
                p.push_back(uv[2 * i]), p.push_back(uv[2 * i + 1]);
                u.push_back(p);
            }
            obj["uvs"] = u;
        }
        for (const char* k : {"S", "faceIndices", "edgeLength"})
            if (ps.has(k)) ps.get(k), warn(loc, type + ": '" + k + "' is not read");
        // Closed (every edge shared by two triangles): only then may it hold a medium.
        std::map<std::pair<int, int>, int> edges;
        for (const auto& f : tris)
            for (int e = 0; e < 3; ++e)
                ++edges[{std::min(f[e], f[(e + 1) % 3]), std::max(f[e], f[(e + 1) % 3])}];
        *closed = !edges.empty();
        for (const auto& [e, n] : edges)
            if (n != 2) *closed = false;
        return obj;
    }

    // A colour parameter (rgb, spectrum, blackbody, or a texture's name) as a snell
    // value: a number, [r, g, b], or a texture.
    // How a tabulated spectrum becomes RGB: a reflectance or another unbounded value
    // (its colour under D65: a flat 1 is white), a light's (pbrt-v4 divides it by its
    // luminance), or a medium's emission (as it is).
    enum class Spd { kReflectance, kLight, kEmission };
    YAML::Node color_value(Params& ps, const std::string& name, const YAML::Node& def,
                           Spd spd) {
        Param* p = ps.get(name);
        if (!p) return def;
        if (p->type == "texture") {
            if (p->str.size() != 1)
                fail(p->loc, "'" + name + "': expected a texture name");
            auto it = textures_.find(p->str[0]);
            if (it == textures_.end())
                fail(p->loc, "no texture named '" + p->str[0] + "'");
            return YAML::Clone(it->second);
        }
        if (p->type == "float") {
            if (p->num.size() != 1) fail(p->loc, "'" + name + "': expected one number");
            return YAML::Node(p->num[0]);
        }
        if (p->type == "rgb" || p->type == "color") {
            if (p->num.size() != 3)
                fail(p->loc, "'" + name + "': expected three numbers");
            return color_node({p->num[0], p->num[1], p->num[2]});
        }
        if (p->type == "blackbody") {
            if (p->num.size() != 1)
                fail(p->loc, "'" + name + "': expected a temperature");
            std::string error;
            SpectrumPtr s =
                named_light_spectrum("blackbody " + std::to_string(p->num[0]), &error);
            if (!s) fail(p->loc, error);
            return color_node(xyz_to_rgb(ColorSpace::kSrgb) * spectrum_to_xyz(*s));
        }
        if (p->type == "spectrum") {
            if (!p->str.empty()) {
                std::string error;
                std::string n = p->str[0];
                if (n.rfind("stdillum-", 0) == 0) {
                    SpectrumPtr s = named_light_spectrum(n.substr(9), &error);
                    if (s)
                        return color_node(xyz_to_rgb(ColorSpace::kSrgb) *
                                          spectrum_to_xyz(*s));
                }
                warn(p->loc, "the named spectrum '" + n + "' is not known here; using 1");
                return YAML::Node(1.0);
            }
            if (p->num.size() < 4 || p->num.size() % 2)
                fail(p->loc, "'" + name + "': expected wavelength-value pairs");
            Color rgb = tabulated_spectrum_rgb(p->num, spd != Spd::kReflectance);
            if (spd == Spd::kLight) {
                double y = rgb.luminance();
                if (!(y > 0))
                    fail(p->loc, "'" + name + "': the spectrum has no luminance");
                rgb = rgb / y;
            }
            return color_node(rgb);
        }
        fail(p->loc, "'" + name + "': expected a colour, not a " + p->type);
    }

    // An emitter's radiance: the YAML value (colour times scale).
    YAML::Node emitted(Params& ps, const std::string& name, const Color& def,
                       double scale, const Loc&, Spd spd = Spd::kLight) {
        YAML::Node v = color_value(ps, name, color_node(def), spd);
        if (v.IsScalar()) return YAML::Node(v.as<double>() * scale);
        if (v.IsSequence())
            return color_node(
                Color(v[0].as<double>(), v[1].as<double>(), v[2].as<double>()) * scale);
        return v;  // a texture
    }

    YAML::Node float_value(Params& ps, const std::string& name, double def) {
        Param* p = ps.get(name);
        if (!p) return YAML::Node(def);
        if (p->type == "texture") {
            auto it = textures_.find(p->str.empty() ? "" : p->str[0]);
            if (it == textures_.end())
                fail(p->loc,
                     "no texture named '" + (p->str.empty() ? "" : p->str[0]) + "'");
            return YAML::Clone(it->second);
        }
        if (p->num.size() != 1) fail(p->loc, "'" + name + "': expected one number");
        return YAML::Node(p->num[0]);
    }

    void roughness(Params& ps, YAML::Node& m, const Loc& loc) {
        bool remap = ps.boolean("remaproughness", true);
        auto alpha = [&](const std::string& k) -> YAML::Node {
            YAML::Node v = float_value(ps, k, 0);
            if (v.IsScalar()) return YAML::Node(alpha_of(v.as<double>(), remap));
            if (remap) warn(loc, "a roughness texture is used as alpha (not remapped)");
            return v;
        };
        if (ps.has("uroughness") || ps.has("vroughness")) {
            // pbrt-v4 takes 'roughness' for whichever of the two is missing.
            std::string u = ps.has("uroughness") ? "uroughness" : "roughness";
            std::string v = ps.has("vroughness") ? "vroughness" : "roughness";
            m["roughness_u"] = alpha(u);
            m["roughness_v"] = alpha(v);
            ps.get("roughness");
        } else {
            m["roughness"] = alpha("roughness");
        }
    }

    static YAML::Node vec2_node(double a, double b) {
        YAML::Node n(YAML::NodeType::Sequence);
        n.SetStyle(YAML::EmitterStyle::Flow);
        n.push_back(a), n.push_back(b);
        return n;
    }

    // The coat of pbrt-v4's coateddiffuse (keys bare) and coatedconductor (keys after
    // "interface."): its index, roughness (snell's coated materials take one, the u
    // one where two differ) and layer.
    void coat(Params& ps, YAML::Node& m, const Loc& loc, const std::string& pre) {
        Param* eta = ps.get(pre + "eta");
        if (eta && eta->num.size() == 1 && eta->type != "spectrum")
            m["ior"] = eta->num[0];
        else if (eta)
            warn(eta->loc, "a coat's index is read as a number only; 1.5 instead");
        if (!m["ior"].IsDefined()) m["ior"] = 1.5;
        bool remap = ps.boolean("remaproughness", true);
        std::string rk =
            ps.has(pre + "uroughness") ? pre + "uroughness" : pre + "roughness";
        YAML::Node r = float_value(ps, rk, 0);
        if (ps.has(pre + "vroughness")) {
            Param* v = ps.get(pre + "vroughness");
            if (!(r.IsScalar() && v->num.size() == 1 && v->num[0] == r.as<double>()))
                warn(loc, "an anisotropic coat is read with its u roughness");
        }
        ps.get(pre + "roughness");
        const char* key = pre.empty() ? "roughness" : "coat_roughness";
        if (r.IsScalar()) {
            m[key] = alpha_of(r.as<double>(), remap);
        } else {
            if (remap) warn(loc, "a roughness texture is used as alpha (not remapped)");
            m[key] = r;
        }
        m["thickness"] = ps.number("thickness", 0.01);
        m["max_depth"] = ps.integer("maxdepth", 10);
        m["samples"] = ps.integer("nsamples", 1);
        m["pbrt_weights"] = true;  // evaluated as pbrt-v4 evaluates it
        Param* albedo = ps.get("albedo");
        if (albedo && !(albedo->num.size() == 1 && albedo->num[0] == 0))
            warn(albedo->loc, "the scattering albedo inside a coat is not read (0)");
        ps.get("g");
    }

    YAML::Node material(const std::string& type, Params& ps, const Loc& loc) {
        YAML::Node m;
        // pbrt-v4's shading-normal perturbations: a displacement (a float texture,
        // bump-mapped) or, without one, a normal map (an image of tangent-space normals
        // read as linear values, in the frame of dp/du and the normal, at pbrt's
        // image-texture (u, 1 - v) as snell's image textures are).
        const bool has_bump = ps.has("displacement");
        YAML::Node bump = has_bump ? float_value(ps, "displacement", 0) : YAML::Node();
        std::string normal_map = ps.string("normalmap", "");
        if (has_bump && !normal_map.empty()) {
            warn(loc,
                 "a material with a 'displacement' ignores its 'normalmap', as "
                 "pbrt-v4 does");
            normal_map.clear();
        }
        ps.get("type");
        if (type == "diffuse") {
            m["type"] = "diffuse";
            m["reflectance"] =
                color_value(ps, "reflectance", YAML::Node(0.5), Spd::kReflectance);
        } else if (type == "conductor" || type == "coatedconductor") {
            const bool coated = type == "coatedconductor";
            m["type"] = coated ? "coated_conductor" : "conductor";
            std::string prefix = coated ? "conductor." : "";
            if (coated) coat(ps, m, loc, "interface.");
            Param* eta = ps.get(prefix + "eta");
            Param* k = ps.get(prefix + "k");
            Param* refl = ps.get("reflectance");
            std::string metal;
            auto named = [&](Param* p) -> std::string {
                if (!p || p->str.size() != 1) return "";
                const std::string& s = p->str[0];
                if (s.rfind("metal-", 0) != 0) return "";
                size_t dash = s.find('-', 6);
                return dash == std::string::npos ? "" : s.substr(6, dash - 6);
            };
            std::string ne = named(eta), nk = named(k);
            auto known = [](const std::string& n) {
                for (const auto& m : metal_names())
                    if (m == n) return true;
                return false;
            };
            if (refl && coated) {
                refl->used = false;
                m["reflectance"] =
                    color_value(ps, "reflectance", YAML::Node(1.0), Spd::kReflectance);
                Param* r = ps.get("conductor.roughness");
                double a = r && r->num.size() == 1 ? r->num[0] : 0;
                m["roughness"] = alpha_of(a, ps.boolean("remaproughness", true));
                return m;
            }
            if (refl) {
                // pbrt-v4: the conductor of index 1 + i 2 sqrt(r) / sqrt(1 - r), whose
                // reflectance at normal incidence is r (snell's conductor reflectance,
                // computed at each wavelength as pbrt-v4 does; a texture too).
                refl->used = false;
                m["reflectance"] =
                    color_value(ps, "reflectance", YAML::Node(1.0), Spd::kReflectance);
                roughness(ps, m, loc);
                return m;
            }
            if (!eta && !k) {
                m["metal"] = "Cu";  // pbrt-v4's default: metal-Cu-eta, metal-Cu-k
            } else if (!ne.empty() && ne == nk && known(ne)) {
                m["metal"] = ne;
            } else {
                auto value = [&](Param* p, const std::string& key,
                                 double def) -> std::optional<YAML::Node> {
                    if (!p) return YAML::Node(def);
                    if (!p->str.empty()) {
                        warn(p->loc, "the spectrum '" + p->str[0] +
                                         "' is not known here; using Cu");
                        return std::nullopt;
                    }
                    p->used = false;
                    return color_value(ps, key, YAML::Node(def), Spd::kReflectance);
                };
                auto e = value(eta, prefix + "eta", 1), kk = value(k, prefix + "k", 0);
                if (!e || !kk) {
                    m["metal"] = "Cu";
                } else {
                    m["eta"] = *e;
                    m["k"] = *kk;
                }
            }
            if (coated) {
                Param* r = ps.get("conductor.roughness");
                double a = r && r->num.size() == 1 ? r->num[0] : 0;
                if (ps.has("conductor.uroughness"))
                    a = ps.number("conductor.uroughness", 0),
                    ps.get("conductor.vroughness");
                m["roughness"] = alpha_of(a, ps.boolean("remaproughness", true));
            } else {
                roughness(ps, m, loc);
            }
        } else if (type == "dielectric" || type == "thindielectric") {
            m["type"] = "dielectric";
            Param* eta = ps.get("eta");
            if (eta && !eta->str.empty()) {
                // pbrt-v4's named glasses that snell has.
                std::string n = eta->str[0];
                static const std::map<std::string, std::string> kGlass = {
                    {"glass-BK7", "BK7"},     {"glass-BAF10", "BAF10"},
                    {"glass-FK51A", "FK51A"}, {"glass-LASF9", "LASF9"},
                    {"glass-F5", "SF5"},      {"glass-F10", "SF10"},
                    {"glass-SF11", "SF11"},   {"glass-F11", "SF11"}};
                auto it = kGlass.find(n);
                if (it != kGlass.end() && !it->second.empty()) {
                    m["ior"] = it->second;
                } else {
                    warn(eta->loc, "the glass '" + n + "' is not known here; ior 1.5");
                    m["ior"] = 1.5;
                }
            } else if (eta && eta->type == "spectrum" && eta->num.size() >= 4 &&
                       eta->num.size() % 2 == 0) {
                // A tabulated index: snell's table law, interpolated as pbrt-v4 does.
                YAML::Node pairs(YAML::NodeType::Sequence);
                pairs.SetStyle(YAML::EmitterStyle::Flow);
                for (double v : eta->num) pairs.push_back(v);
                m["ior"]["table"] = pairs;
            } else {
                double e = eta && eta->num.size() == 1 ? eta->num[0] : 1.5;
                if (!(e >= 1)) {
                    warn(loc, "dielectric: an index below 1 is read as its inverse");
                    e = e > 0 ? 1 / e : 1.5;
                }
                m["ior"] = e;
            }
            if (type == "thindielectric") {
                m["thin"] = true;
            } else {
                roughness(ps, m, loc);
            }
        } else if (type == "coateddiffuse") {
            // A dielectric coat over a diffuse base, by pbrt-v4's own random walk.
            m["type"] = "coated_diffuse";
            m["reflectance"] =
                color_value(ps, "reflectance", YAML::Node(0.5), Spd::kReflectance);
            coat(ps, m, loc, "");
        } else if (type == "mix") {
            Param* list = ps.get("materials");
            if (!list || list->str.size() != 2)
                fail(loc, "mix: expected \"string materials\" [two names]");
            YAML::Node names(YAML::NodeType::Sequence);
            names.SetStyle(YAML::EmitterStyle::Flow);
            for (const std::string& n : list->str) {
                if (!materials_.count(n))
                    fail(list->loc, "mix: no material named '" + n + "'");
                names.push_back(safe_name(n));
            }
            m["type"] = "mix";
            m["materials"] = names;
            m["amount"] = float_value(ps, "amount", 0.5);
        } else if (type == "interface") {
            m["type"] = "interface";
        } else if (type == "diffusetransmission") {
            // pbrt-v4's: Lambertian reflectance and transmittance (0.25 each), both
            // times "scale".
            m["type"] = "diffuse_transmission";
            double k = ps.number("scale", 1);
            for (const char* key : {"reflectance", "transmittance"}) {
                YAML::Node v = color_value(ps, key, YAML::Node(0.25), Spd::kReflectance);
                if (k != 1) {
                    if (v.IsScalar()) {
                        v = YAML::Node(v.as<double>() * k);
                    } else if (v.IsSequence()) {
                        v = color_node(Color(v[0].as<double>(), v[1].as<double>(),
                                             v[2].as<double>()) *
                                       k);
                    } else {
                        YAML::Node prod;
                        prod["type"] = "product";
                        prod["a"] = v;
                        prod["b"] = k;
                        v = prod;
                    }
                }
                m[key] = v;
            }
        } else if (type == "measured") {
            // An RGL database BRDF (Dupuy and Jakob 2018), read as pbrt-v4 reads it.
            std::string f = ps.string("filename", "");
            if (f.empty()) fail(loc, "measured: expected a \"string filename\"");
            m["type"] = "measured";
            m["file"] = file_name(f);
        } else if (type == "" || type == "none") {
            m["type"] = "interface";
        } else {
            warn(loc, "the material '" + type + "' is not read; diffuse 0.5 instead");
            for (Param& p : ps.list) p.used = true;
            m["type"] = "diffuse";
            m["reflectance"] = 0.5;
        }
        std::string made = m["type"] ? m["type"].Scalar() : "";
        if ((has_bump || !normal_map.empty()) && (made == "mix" || made == "interface")) {
            warn(loc, "a '" + type + "' material has no surface of its own to bump");
        } else if (has_bump && !bump.IsScalar()) {
            m["bump"] = bump;  // a constant displaces, but bends no normal
        } else if (!normal_map.empty()) {
            m["normal_map"] = file_name(normal_map);
        }
        unused(ps, type);
        return m;
    }

    // pbrt-v4's 2D texture mappings: "uv" (with uscale, vscale, udelta, vdelta),
    // "planar", "spherical", "cylindrical".
    std::string mapping_of(Params& ps, const Loc& loc) {
        std::string m = ps.string("mapping", "uv");
        if (m != "uv" && m != "planar" && m != "spherical" && m != "cylindrical")
            fail(loc, "unknown texture mapping '" + m +
                          "' (uv, planar, spherical or cylindrical)");
        return m;
    }
    void uv_transform(Params& ps, YAML::Node& t) {
        double su = ps.number("uscale", 1), sv = ps.number("vscale", 1);
        double du = ps.number("udelta", 0), dv = ps.number("vdelta", 0);
        if (su != 1 || sv != 1) t["uv_scale"] = vec2_node(su, sv);
        if (du != 0 || dv != 0) t["uv_offset"] = vec2_node(du, dv);
    }
    // The texture looked up at coordinates projected from the hit point in the frame
    // the Texture directive's CTM places (pbrt-v4's textureFromRender), mirrored as the
    // world is; planar takes v1, v2, udelta and vdelta.
    YAML::Node projected(const YAML::Node& inner, const std::string& mapping,
                         Params& ps) {
        if (!world_begun_) start_world();
        YAML::Node t;
        t["type"] = "projected";
        t["projection"] = mapping;
        t["transform"] = matrix_node(mirror_ * gs_.ctm[0]);
        if (mapping == "planar") {
            std::vector<double> a = ps.numbers("v1", 3), b = ps.numbers("v2", 3);
            if (a.size() == 3) t["v1"] = vec_node({a[0], a[1], a[2]});
            if (b.size() == 3) t["v2"] = vec_node({b[0], b[1], b[2]});
            double du = ps.number("udelta", 0), dv = ps.number("vdelta", 0);
            if (du != 0 || dv != 0) t["offset"] = vec2_node(du, dv);
        }
        t["texture"] = inner;
        return t;
    }

    YAML::Node texture(const std::string& cls, Params& ps, const Loc& loc) {
        YAML::Node t;
        if (cls == "imagemap") {
            std::string f = ps.string("filename", "");
            if (f.empty()) fail(loc, "imagemap: expected a \"string filename\"");
            t["type"] = "image";
            t["file"] = file_name(f);
            // pbrt-v4 decodes a PNG's 8-bit values by "encoding" (sRGB unless it says
            // linear or "gamma G"), and a JPEG's (or any 8-bit format stb reads) as sRGB
            // whatever it says; float formats are linear.
            std::string ext = fs::path(f).extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
            std::string enc = ps.string("encoding", "sRGB");
            if (ext != ".png") enc = "sRGB";
            if (enc == "sRGB") enc = "srgb";
            if (enc != "srgb" && enc != "linear" && enc.rfind("gamma ", 0) != 0) {
                warn(loc, "imagemap: the encoding '" + enc + "' is read as sRGB");
                enc = "srgb";
            }
            t["encoding"] = enc;
            std::string mapping = mapping_of(ps, loc);
            if (mapping == "uv") uv_transform(ps, t);
            if (double k = ps.number("scale", 1); k != 1) t["scale"] = k;
            if (ps.boolean("invert", false)) t["invert"] = true;
            std::string wrap = ps.string("wrap", "repeat");
            if (wrap == "black" || wrap == "clamp") {
                t["wrap"] = wrap;
            } else if (wrap == "octahedralsphere") {
                t["wrap"] = "octahedral";
            } else if (wrap != "repeat") {
                warn(loc, "imagemap: wrap '" + wrap + "' is read as repeat");
            }
            for (const char* k : {"filter", "maxanisotropy"}) ps.get(k);
            if (mapping != "uv") t = projected(t, mapping, ps);
        } else if (cls == "checkerboard") {
            t["type"] = "checker";
            t["a"] = color_value(ps, "tex1", YAML::Node(1.0), Spd::kReflectance);
            t["b"] = color_value(ps, "tex2", YAML::Node(0.0), Spd::kReflectance);
            double su = ps.number("uscale", 1), sv = ps.number("vscale", 1);
            double du = ps.number("udelta", 0), dv = ps.number("vdelta", 0);
            if (ps.number("dimension", 2) == 3) {
                warn(loc,
                     "checkerboard: a 3D checkerboard is read in the object's frame, "
                     "with the u scale");
                t["scale"] = su != 0 ? 1 / std::abs(su) : 1;
            } else {
                // pbrt-v4's 2D checks in (u, v) (unfiltered: snell has no ray
                // differentials, so the pixel filter alone smooths their edges).
                t["space"] = "uv";
                std::string mapping = mapping_of(ps, loc);
                if (mapping == "uv") {
                    if (su != 1 || sv != 1) t["uv_scale"] = vec2_node(su, sv);
                    if (du != 0 || dv != 0) t["uv_offset"] = vec2_node(du, dv);
                } else {
                    t = projected(t, mapping, ps);
                }
            }
        } else if (cls == "mix") {
            t["type"] = "mix";
            t["a"] = color_value(ps, "tex1", YAML::Node(0.0), Spd::kReflectance);
            t["b"] = color_value(ps, "tex2", YAML::Node(1.0), Spd::kReflectance);
            t["amount"] = float_value(ps, "amount", 0.5);
        } else if (cls == "directionmix") {
            // tex1 where the normal is along dir (taken by the directive's transform),
            // tex2 where it is across.
            if (!world_begun_) start_world();
            t["type"] = "direction_mix";
            t["a"] = color_value(ps, "tex1", YAML::Node(0.0), Spd::kReflectance);
            t["b"] = color_value(ps, "tex2", YAML::Node(1.0), Spd::kReflectance);
            std::vector<double> d = ps.numbers("dir", 3);
            Vector3 dir = d.size() == 3 ? Vector3(d[0], d[1], d[2]) : Vector3(0, 1, 0);
            if (d.size() > 3) fail(loc, "directionmix: 'dir' takes three numbers");
            dir = apply_vector(mirror_ * gs_.ctm[0], dir);
            if (!(length(dir) > 0)) fail(loc, "directionmix: 'dir' is the zero vector");
            t["direction"] = vec_node(normalize(dir));
        } else if (cls == "fbm" || cls == "wrinkled" || cls == "windy") {
            // Perlin noise in the frame of the Texture directive's transform.
            if (!world_begun_) start_world();
            t["type"] = "noise";
            t["noise"] = cls;
            if (cls != "windy") {
                // Clamped before the conversion: a number past int's range has none.
                t["octaves"] =
                    static_cast<int>(std::clamp(ps.number("octaves", 8), 1.0, 30.0));
                t["roughness"] = std::clamp(ps.number("roughness", 0.5), 0.0, 1.0);
            }
            t["transform"] = matrix_node(mirror_ * gs_.ctm[0]);
            if (std::string m = ps.string("mapping", "point"); m != "point")
                warn(loc, cls + ": the 3D mapping '" + m + "' is read as 'point'");
        } else if (cls == "constant") {
            Param* v = ps.get("value");
            if (v) v->used = false;
            return color_value(ps, "value", YAML::Node(1.0), Spd::kReflectance);
        } else if (cls == "scale") {
            YAML::Node a = color_value(ps, "tex", YAML::Node(1.0), Spd::kReflectance);
            Param* s = ps.get("scale");
            double k = s && s->num.size() == 1 ? s->num[0] : 1;
            if (!s || s->type != "texture") {
                if (a.IsScalar()) return YAML::Node(a.as<double>() * k);
                if (a.IsSequence())
                    return color_node(
                        Color(a[0].as<double>(), a[1].as<double>(), a[2].as<double>()) *
                        k);
            }
            // A texture times a number or a texture.
            if (s) s->used = false;
            t["type"] = "product";
            t["a"] = a;
            t["b"] = float_value(ps, "scale", 1);
        } else {
            warn(loc, "the texture '" + cls + "' is not read; constant 0.5 instead");
            for (Param& p : ps.list) p.used = true;
            return YAML::Node(0.5);
        }
        unused(ps, cls);
        return t;
    }

    void light(const std::string& type, Params& ps, const Loc& loc) {
        if (!world_begun_) start_world();
        YAML::Node l;
        double scale = ps.number("scale", 1);
        if (ps.has("power")) ps.get("power"), warn(loc, type + ": 'power' is not read");
        // A light's spectrum: RGB as snell's colour, a CIE illuminant or blackbody as its
        // spectrum (each at luminance 1, as pbrt-v4 normalizes them).
        auto radiance = [&](const std::string& key) {
            Param* p = ps.get(key);
            l["intensity"] = scale;
            if (!p) return;
            if (p->type == "blackbody" && p->num.size() == 1) {
                l["spectrum"] = "blackbody " + std::to_string(p->num[0]);
                return;
            }
            if (p->type == "spectrum" && p->str.size() == 1 &&
                p->str[0].rfind("stdillum-", 0) == 0) {
                std::string error;
                if (named_light_spectrum(p->str[0].substr(9), &error)) {
                    l["spectrum"] = p->str[0].substr(9);
                    return;
                }
            }
            p->used = false;
            YAML::Node v = color_value(ps, key, YAML::Node(1.0), Spd::kLight);
            if (!v.IsScalar() && !v.IsSequence())
                fail(p->loc, "a light's colour cannot be a texture");
            l["color"] = v;
        };
        Matrix4 m = mirror_ * gs_.ctm[0];
        if (type == "point") {
            l["type"] = "point";
            auto from = ps.numbers("from", 3);
            Vector3 f =
                from.empty() ? Vector3(0, 0, 0) : Vector3(from[0], from[1], from[2]);
            l["position"] = vec_node(apply_point(m, f));
            radiance("I");
        } else if (type == "spot") {
            l["type"] = "spot";
            auto from = ps.numbers("from", 3), to = ps.numbers("to", 3);
            Vector3 f =
                from.empty() ? Vector3(0, 0, 0) : Vector3(from[0], from[1], from[2]);
            Vector3 t = to.empty() ? Vector3(0, 0, 1) : Vector3(to[0], to[1], to[2]);
            Vector3 d = apply_vector(m, t - f);
            if (!(length(d) > 0)) fail(loc, "spot: 'from' and 'to' are the same point");
            double cone = ps.number("coneangle", 30),
                   delta = ps.number("conedeltaangle", 5);
            if (!(cone > 0 && cone < 180))
                fail(loc, "spot: 'coneangle' must be in (0, 180)");
            l["position"] = vec_node(apply_point(m, f));
            l["direction"] = vec_node(d);
            l["angle"] = cone;
            l["inner_angle"] = std::clamp(cone - delta, 0.0, cone);
            radiance("I");
        } else if (type == "distant") {
            l["type"] = "directional";
            auto from = ps.numbers("from", 3), to = ps.numbers("to", 3);
            Vector3 f =
                from.empty() ? Vector3(0, 0, 0) : Vector3(from[0], from[1], from[2]);
            Vector3 t = to.empty() ? Vector3(0, 0, 1) : Vector3(to[0], to[1], to[2]);
            Vector3 d = apply_vector(m, t - f);  // the way the light travels
            if (!(length(d) > 0))
                fail(loc, "distant: 'from' and 'to' are the same point");
            l["direction"] = vec_node(d);
            radiance("L");
        } else if (type == "infinite") {
            l["type"] = "environment";
            if (ps.has("portal"))
                ps.get("portal"), warn(loc, "infinite: 'portal' is not read");
            double illuminance = ps.number("illuminance", -1);
            std::string file = ps.string("filename", "");
            if (file.empty()) {
                radiance("L");
                // pbrt-v4: a uniform sky of radiance L gives pi L on an upward patch;
                // L's own luminance is not divided out for RGB (pbrt-v4 divides by its
                // illuminant's, D65 at luminance 1 here), and other spectra are at
                // luminance 1 already.
                if (illuminance > 0) l["intensity"] = scale * illuminance / kPi;
            } else {
                if (ps.has("L")) fail(loc, "infinite: both 'L' and 'filename' are given");
                infinite_image(file, illuminance, scale, m, loc, &l);
            }
        } else {
            warn(loc, "the light '" + type + "' is not read");
            for (Param& p : ps.list) p.used = true;
            return;
        }
        unused(ps, type);
        out_.sources.add("lights/" + std::to_string(lights_.size()), loc);
        lights_.push_back(l);
    }

    // An infinite light's image: pbrt-v4's equal-area square, oriented by the light's
    // transform (its linear part, made orthonormal if it is not), at `scale`, and
    // scaled to `illuminance` (if > 0) as pbrt-v4 measures it: the map's luminance
    // times cos over its upper hemisphere (+z of the light), each texel weighted
    // 2 pi / texels.
    void infinite_image(const std::string& file, double illuminance, double scale,
                        const Matrix4& m, const Loc& loc, YAML::Node* l) {
        (*l)["file"] = file_name(file);
        (*l)["mapping"] = "equal_area";
        bool stretched = false;
        std::optional<Matrix4> r = map_orientation(m, &stretched);
        if (!r) fail(loc, "infinite: its transform is singular");
        if (stretched)
            warn(loc,
                 "infinite: its transform stretches directions; read as the nearest "
                 "rotation");
        if (!(*r == Matrix4::identity())) (*l)["transform"] = matrix_node(*r);
        (*l)["intensity"] = scale;
        if (illuminance <= 0) return;
        fs::path path =
            fs::path(file).is_absolute() ? fs::path(file) : fs::path(base_dir_) / file;
        Image image;
        try {
            image = read_image(path.string());
        } catch (const ImageError& e) {
            fail(loc, std::string("infinite: ") + e.what());
        }
        // pbrt-v4 weighs the first three channels in the order the file stores them
        // by R's, G's and B's luminance weights: an EXR lists its channels by name
        // (B, G, R; or A, B, G with alpha), other formats R, G, B. Done the same here,
        // so that a scene comes out as bright as pbrt-v4 renders it.
        std::vector<std::string> order = {"R", "G", "B"};
        try {
            if (image_format_for(path.string()) == "exr")
                order = exr_channels(path.string());
        } catch (const ImageError& e) {
            fail(loc, std::string("infinite: ") + e.what());
        }
        order.resize(3);
        const double lum[3] = {0.2126, 0.7152, 0.0722};
        double e = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                Vector3 w = equal_area_square_to_sphere(
                    {(x + 0.5) / image.width, (y + 0.5) / image.height});
                if (w.z <= 0) continue;
                const Color& v = image.at(x, y);
                for (int c = 0; c < 3; ++c) {
                    const std::string& n = order[c];
                    double value = n == "R"   ? v.r
                                   : n == "G" ? v.g
                                   : n == "B" ? v.b
                                   : n == "A" ? 1.0
                                              : 0.0;
                    e += value * lum[c] * w.z;
                }
            }
        e *= 2 * kPi / (double(image.width) * image.height);
        if (!(e > 0))
            fail(loc, "infinite: 'illuminance' of a map dark above its horizon");
        (*l)["intensity"] = scale * illuminance / e;
    }

    // A medium's sigma_a or sigma_s (a number or RGB, default `def`) times `scale`.
    YAML::Node coefficient(Params& ps, const std::string& key, double def, double scale,
                           const Loc& loc) {
        YAML::Node v = color_value(ps, key, YAML::Node(def), Spd::kReflectance);
        if (v.IsScalar()) return YAML::Node(v.as<double>() * scale);
        if (!v.IsSequence()) fail(loc, "medium: '" + key + "' cannot be a texture");
        return color_node(Color(v[0].as<double>(), v[1].as<double>(), v[2].as<double>()) *
                          scale);
    }

    // A medium's corner p0 or p1: 3 numbers, `def` in each when absent.
    Point3 corner(Params& ps, const std::string& key, double def, const Loc& loc) {
        std::vector<double> v = ps.numbers(key, 3);
        if (v.empty()) return Point3(def, def, def);
        if (v.size() != 3) fail(loc, "medium: '" + key + "' takes 3 numbers");
        return Point3(v[0], v[1], v[2]);
    }

    // pbrt-v4's uniformgrid medium, as snell's grid medium: pbrt-v4 places sample (i, j,
    // k) of its nx x ny x nz densities at the centre of cell (i, j, k) of the box p0 to
    // p1 and interpolates toward zero past the outer samples; snell's grid points span
    // its box corner to corner, so the grid is written with a border of zeros, in a box
    // half a cell beyond p0 and p1 (pbrt-v4 also stops at p0 and p1: in that outer half
    // cell snell keeps the fading density pbrt-v4 cuts off), in the medium's space,
    // which the directive's transform places in the world.
    void uniform_grid(const std::string& name, Params& ps, const Loc& loc) {
        int n[3] = {ps.integer("nx", 1), ps.integer("ny", 1), ps.integer("nz", 1)};
        for (int a = 0; a < 3; ++a)
            if (n[a] < 1 || n[a] > 4094)
                fail(loc, "uniformgrid: nx, ny and nz must be from 1 to 4094");
        std::vector<double> density = ps.numbers("density", 1);
        if (density.size() != size_t(n[0]) * n[1] * n[2])
            fail(loc, "uniformgrid: " + std::to_string(density.size()) +
                          " density values for nx * ny * nz = " +
                          std::to_string(size_t(n[0]) * n[1] * n[2]));
        for (const char* k : {"Le", "Lescale", "temperature", "temperaturecutoff",
                              "temperatureoffset", "temperaturescale"})
            if (ps.has(k)) {
                ps.get(k);
                warn(loc, std::string("uniformgrid: '") + k + "' (emission) is not read");
            }
        Point3 p0 = corner(ps, "p0", 0, loc), p1 = corner(ps, "p1", 1, loc);
        Bounds3 box(p0, p1);  // pbrt-v4's bounds: index 0 at the low corner
        Matrix4 world = mirror_ * gs_.ctm[0];
        if (!world.inverse())
            fail(loc, "uniformgrid: the medium's transform is singular");
        YAML::Node m;
        m["type"] = "grid";
        YAML::Node res(YAML::NodeType::Sequence);
        res.SetStyle(YAML::EmitterStyle::Flow);
        Vector3 half = (box.hi - box.lo) * 0.5;
        for (int a = 0; a < 3; ++a) {
            half[a] /= n[a];
            res.push_back(n[a] + 2);
        }
        m["min"] = vec_node(box.lo - half - Point3());
        m["max"] = vec_node(box.hi + half - Point3());
        m["resolution"] = res;
        m["transform"] = matrix_node(world);
        YAML::Node values(YAML::NodeType::Sequence);
        values.SetStyle(YAML::EmitterStyle::Flow);
        for (int k = -1; k <= n[2]; ++k)
            for (int j = -1; j <= n[1]; ++j)
                for (int i = -1; i <= n[0]; ++i) {
                    bool inside =
                        i >= 0 && i < n[0] && j >= 0 && j < n[1] && k >= 0 && k < n[2];
                    double d = inside ? density[(size_t(k) * n[1] + j) * n[0] + i] : 0;
                    values.push_back(std::max(d, 0.0));
                }
        m["density"] = values;
        double scale = ps.number("scale", 1);
        for (const char* key : {"sigma_a", "sigma_s"})
            m[key] = coefficient(ps, key, 1, scale, loc);
        m["g"] = ps.number("g", 0);
        unused(ps, "medium");
        media_[name] = m;
        out_.sources.add("media/" + name, loc);
    }

    // pbrt-v4's cloud medium, as snell's cloud (baked into a grid at load): its noise
    // parameters, its box p0 to p1 in the medium's space, placed by the directive's
    // transform.
    void cloud(const std::string& name, Params& ps, const Loc& loc) {
        Matrix4 world = mirror_ * gs_.ctm[0];
        YAML::Node m;
        m["type"] = "cloud";
        for (const char* k : {"density", "wispiness", "frequency"})
            m[k] = ps.number(k, std::string(k) == "frequency" ? 5 : 1);
        m["min"] = vec_node(corner(ps, "p0", 0, loc) - Point3());
        m["max"] = vec_node(corner(ps, "p1", 1, loc) - Point3());
        for (const char* key : {"sigma_a", "sigma_s"})
            m[key] = coefficient(ps, key, 1, 1, loc);  // pbrt-v4's cloud has no scale
        m["g"] = ps.number("g", 0);
        m["transform"] = matrix_node(world);
        unused(ps, "medium");
        media_[name] = m;
        out_.sources.add("media/" + name, loc);
    }

    void medium(const std::string& name, Params& ps, const Loc& loc) {
        std::string type = ps.string("type", "");
        if (type == "cloud") {
            cloud(name, ps, loc);
            return;
        }
        if (type == "uniformgrid") {
            uniform_grid(name, ps, loc);
            return;
        }
        if (type != "homogeneous") {
            warn(loc, "the medium '" + name + "' of type '" + type +
                          "' is not read (snell reads pbrt's homogeneous media)");
            for (Param& p : ps.list) p.used = true;
            return;
        }
        if (ps.has("preset")) ps.get("preset"), warn(loc, "medium: 'preset' is not read");
        double scale = ps.number("scale", 1);
        YAML::Node m;
        m["sigma_a"] = coefficient(ps, "sigma_a", 1, scale, loc);
        m["sigma_s"] = coefficient(ps, "sigma_s", 1, scale, loc);
        m["g"] = ps.number("g", 0);
        if (ps.has("Le")) {
            double ls = ps.number("Lescale", 1);
            m["Le"] = emitted(ps, "Le", Color(0), ls, loc, Spd::kEmission);
        }
        unused(ps, "medium");
        media_[name] = m;
        out_.sources.add("media/" + name, loc);
    }

    // --- the result ---
    PbrtSceneText finish() {
        if (!stack_.empty()) warn(Loc{top_, 0, 0}, "the file ends inside AttributeBegin");
        YAML::Node root;
        root["version"] = 1;
        int w = film_params_.integer("xresolution", 1280);
        int h = film_params_.integer("yresolution", 720);
        if (w < 1 || h < 1)
            fail(Loc{top_, 0, 0}, "Film: the resolution must be positive");
        film_params_.get("filename");
        for (const char* k : {"iso", "exposuretime", "sensor", "savefp16",
                              "maxcomponentvalue", "diagonal"})
            film_params_.get(k);
        YAML::Node image;
        image["width"] = w;
        image["height"] = h;
        // The part of the image rendered: pbrt-v4's cropwindow (which wins over
        // pixelbounds, as there), clamped to [0, 1]; or pixelbounds, clamped to the
        // image.
        std::vector<double> cw = film_params_.numbers("cropwindow", 4);
        std::vector<double> pb = film_params_.numbers("pixelbounds", 4);
        if (cw.size() > 4 || pb.size() > 4)
            fail(film_loc_, "Film: 'cropwindow' and 'pixelbounds' take 4 numbers");
        if (cw.size() == 4) {
            if (pb.size() == 4)
                warn(film_loc_,
                     "Film: both 'pixelbounds' and 'cropwindow'; the crop "
                     "window is used, as in pbrt-v4");
            YAML::Node c(YAML::NodeType::Sequence);
            for (double v : cw) c.push_back(std::clamp(v, 0.0, 1.0));
            image["crop"] = c;
        } else if (pb.size() == 4) {
            YAML::Node c(YAML::NodeType::Sequence);
            for (int i = 0; i < 4; ++i)
                c.push_back(static_cast<int>(
                    std::clamp(std::round(pb[i]), 0.0, double(i < 2 ? w : h))));
            if (!(c[1].as<int>() > c[0].as<int>() && c[3].as<int>() > c[2].as<int>()))
                fail(film_loc_, "Film: 'pixelbounds' holds no pixel of the image");
            image["crop_pixels"] = c;
        }
        root["image"] = image;
        root["camera"] = camera(w, h);
        YAML::Node r;
        std::string integ = integrator_type_.empty() ? "volpath" : integrator_type_;
        static const std::map<std::string, std::string> kIntegrators = {
            {"path", "path"},       {"volpath", "volpath"}, {"bdpt", "bdpt"},
            {"sppm", "sppm"},       {"simplepath", "path"}, {"simplevolpath", "volpath"},
            {"randomwalk", "path"}, {"lightpath", "bdpt"}};
        auto it = kIntegrators.find(integ);
        std::string ours = it != kIntegrators.end() ? it->second : "path";
        if (it == kIntegrators.end())
            warn(Loc{top_, 0, 0},
                 "Integrator '" + integ + "' is rendered by snell's path");
        bool media = !media_.empty();
        if (ours == "path" && media) ours = "volpath";
        r["integrator"] = ours;
        r["spectral"] = true;  // pbrt-v4 renders spectra, always
        // pbrt-v4's maxdepth counts bounces (direct light at the first maxdepth
        // vertices, the camera hit included); snell's max_depth the bounces after the
        // camera hit (direct light at max_depth + 1 vertices): one less.
        int maxdepth = integrator_params_.integer("maxdepth", 5);
        if (maxdepth < 1)
            warn(Loc{top_, 0, 0},
                 "Integrator: maxdepth " + std::to_string(maxdepth) +
                     " (emitters seen directly, no light reflected) is rendered with "
                     "direct light (snell's max_depth 0)");
        r["max_depth"] = std::max(maxdepth - 1, 0);
        if (ours == "sppm") {
            // pbrt-v4's SPPM: the initial search radius (1 scene unit unless given) and
            // photons per iteration (one per pixel unless given), as snell's.
            double radius = integrator_params_.number("radius", 1);
            if (!(radius > 0))
                fail(Loc{top_, 0, 0}, "Integrator: 'radius' must be positive");
            r["photon_radius"] = radius;
            double photons = integrator_params_.number("photonsperiteration", -1);
            if (photons > 0)  // snell's range, 1 to 2^32, before the conversion
                r["photons"] =
                    static_cast<int64_t>(std::clamp(photons, 1.0, 4294967296.0));
        }
        if (integrator_params_.boolean("regularize", false)) {
            if (ours == "path" || ours == "volpath")
                r["regularize"] = true;  // pbrt-v4's, as snell's path and volpath do it
            else
                warn(Loc{top_, 0, 0},
                     "Integrator '" + integ +
                         "': 'regularize' is applied by snell's path and "
                         "volpath only; rendered without it");
        }
        for (const char* k : {"lightsampler", "visualizestrategies", "visualizeweights",
                              "photonsperiteration", "radius", "seed"})
            integrator_params_.get(k);
        int spp = sampler_params_.integer("pixelsamples", 16);
        r["samples"] = std::max(spp, 1);
        sampler_params_.get("seed"), sampler_params_.get("randomization");
        static const std::map<std::string, std::string> kSamplers = {
            {"zsobol", "sobol"},         {"sobol", "sobol"},
            {"paddedsobol", "sobol"},    {"halton", "sobol"},
            {"pmj02bn", "sobol"},        {"independent", "independent"},
            {"stratified", "stratified"}};
        if (!sampler_type_.empty()) {
            auto s = kSamplers.find(sampler_type_);
            r["sampler"] = s != kSamplers.end() ? s->second : "sobol";
            sampler_params_.get("xsamples"), sampler_params_.get("ysamples");
            sampler_params_.get("jitter");
        }
        {
            // pbrt-v4's filters and their default radii (gaussian when none is named).
            static const std::map<std::string, std::pair<std::string, double>> kFilters =
                {{"box", {"box", 0.5}},
                 {"triangle", {"triangle", 2}},
                 {"gaussian", {"gaussian", 1.5}},
                 {"mitchell", {"mitchell", 2}},
                 {"sinc", {"blackman_harris", 4}}};
            std::string name = filter_type_.empty() ? "gaussian" : filter_type_;
            auto f = kFilters.find(name);
            if (f == kFilters.end()) {
                warn(Loc{top_, 0, 0}, "PixelFilter '" + name + "' is read as gaussian");
                f = kFilters.find("gaussian");
            }
            r["filter"] = f->second.first;
            r["filter_radius"] = filter_params_.number("xradius", f->second.second);
            if (filter_params_.has("yradius") &&
                filter_params_.number("yradius", 0) != r["filter_radius"].as<double>())
                warn(Loc{top_, 0, 0}, "PixelFilter: 'yradius' is read as 'xradius'");
            for (const char* k : {"sigma", "B", "C", "tau"}) filter_params_.get(k);
        }
        // pbrt-v4's whitebalance: the daylight illuminant at that temperature.
        if (double wb = film_params_.number("whitebalance", 0); wb != 0) {
            if (wb >= 4000 && wb <= 25000)
                r["white_balance"] = wb;
            else
                warn(Loc{top_, 0, 0},
                     "Film: 'whitebalance' outside the daylight locus (4000-25000 K) is "
                     "not read");
        }
        unused(film_params_, "Film");
        unused(sampler_params_, "Sampler");
        unused(integrator_params_, "Integrator");
        unused(filter_params_, "PixelFilter");
        root["render"] = r;
        if (!materials_.empty()) {
            YAML::Node mats;
            for (const auto& [n, m] : materials_) mats[safe_name(n)] = m;
            root["materials"] = mats;
        }
        if (!media_.empty()) {
            YAML::Node md;
            for (const auto& [n, m] : media_) md[n] = m;
            root["media"] = md;
        }
        if (lights_.size() > 0) root["lights"] = lights_;
        if (definitions_.size() > 0) root["definitions"] = definitions_;
        if (objects_root_.size() == 0) fail(Loc{top_, 0, 0}, "the file has no shapes");
        root["objects"] = objects_root_;
        // `snell render` reads this same text, so a file and its conversion render alike.
        YAML::Emitter e;
        e << root;
        out_.yaml = std::string(e.c_str()) + "\n";
        return out_;
    }

    YAML::Node camera(int w, int h) {
        Matrix4 world_from_camera = *camera_from_world_.inverse();  // checked at Camera
        Matrix4 m = mirror_ * world_from_camera;
        Vector3 eye = apply_point(m, {0, 0, 0});
        Vector3 dir = normalize(apply_vector(m, {0, 0, 1}));
        Vector3 up = normalize(apply_vector(m, {0, 1, 0}));
        YAML::Node c;
        c["position"] = vec_node(eye);
        c["look_at"] = vec_node(eye + dir);
        c["up"] = vec_node(up);
        Loc here{top_, 0, 0};
        std::string type = camera_type_.text.empty() ? "perspective" : camera_type_.text;
        if (!camera_type_.text.empty()) here = camera_type_.loc;
        if (type == "perspective") {
            // pbrt's fov spans the image's shorter side; snell's the width.
            double fov = camera_params_.number("fov", 90);
            if (!(fov > 0 && fov < 180)) fail(here, "Camera: 'fov' must be in (0, 180)");
            double aspect = double(w) / h;
            double full =
                aspect >= 1
                    ? 2 * std::atan(std::tan(fov * kPi / 360) * aspect) * 180 / kPi
                    : fov;
            c["fov"] = full;
        } else if (type == "orthographic") {
            // pbrt's screen window is [-1, 1] on the shorter side (camera space units).
            double aspect = double(w) / h;
            c["projection"] = "orthographic";
            c["view_width"] = aspect >= 1 ? 2 * aspect : 2.0;
        } else if (type == "spherical") {
            // pbrt-v4's panorama, in snell's layout: snell's spherical camera looks
            // along the view at its image's centre, with +y up, as its environment maps
            // do; pbrt-v4's looks along camera -x there (equirectangular), or has camera
            // +y at its square's centre (equal-area), so the view and up are those axes.
            std::string mapping = camera_params_.string("mapping", "equalarea");
            c["projection"] = "spherical";
            if (mapping == "equirectangular") {
                c["mapping"] = "equirect";
                dir = normalize(apply_vector(m, {-1, 0, 0}));
                up = normalize(apply_vector(m, {0, 1, 0}));
            } else if (mapping == "equalarea") {
                c["mapping"] = "equal_area";
                dir = normalize(apply_vector(m, {0, -1, 0}));
                up = normalize(apply_vector(m, {0, 0, 1}));
            } else {
                fail(here, "Camera \"spherical\": unknown mapping '" + mapping +
                               "' (pbrt-v4 has \"equalarea\" and \"equirectangular\")");
            }
            c["look_at"] = vec_node(eye + dir);
            c["up"] = vec_node(up);
        } else if (type == "realistic") {
            // snell's realistic camera is pbrt-v4's: the same lens files (millimetres),
            // stop, focusing and exposure.
            std::string lens = camera_params_.string("lensfile", "");
            if (lens.empty())
                fail(here, "Camera \"realistic\": expected a \"string lensfile\"");
            c["projection"] = "realistic";
            c["lens"] = file_name(lens);
            c["aperture_diameter"] = camera_params_.number("aperturediameter", 1);
            c["focus_distance"] = camera_params_.number("focusdistance", 10);
            c["film_diagonal"] = film_params_.number("diagonal", 35);
            // The stop's shape: a built-in one by name, else an image file.
            if (std::string a = camera_params_.string("aperture", ""); !a.empty())
                c["aperture_shape"] =
                    a == "gaussian" || a == "square" || a == "pentagon" || a == "star"
                        ? a
                        : file_name(a);
        } else {
            warn(here, "Camera '" + type +
                           "' is rendered as a perspective camera of 90 degrees");
            for (Param& p : camera_params_.list) p.used = true;
            c["fov"] = 90;
        }
        double lens = camera_params_.number("lensradius", 0);
        if (lens > 0) {
            c["aperture"] = 2 * lens;
            c["focus_distance"] = camera_params_.number("focaldistance", 1e6);
        } else {
            camera_params_.get("focaldistance");
        }
        double open = camera_params_.number("shutteropen", 0),
               close = camera_params_.number("shutterclose", 1);
        bool moving = false;
        for (YAML::Node o : objects_root_)
            if (o["transform_end"]) moving = true;
        if (moving && close > open) {
            YAML::Node s(YAML::NodeType::Sequence);
            s.SetStyle(YAML::EmitterStyle::Flow);
            s.push_back(0), s.push_back(1);
            c["shutter"] = s;
            if (times_[0] != 0 || times_[1] != 1 || open != 0 || close != 1)
                warn(here, "Camera: the shutter and TransformTimes are read as [0, 1]");
        }
        if (camera_params_.has("screenwindow")) {
            camera_params_.get("screenwindow");
            warn(here, "Camera: 'screenwindow' is not read");
        }
        camera_params_.get("frameaspectratio");
        camera_params_.get("lensfile"), camera_params_.get("aperturediameter");
        unused(camera_params_, "Camera");
        if (!camera_medium_.empty() && media_.count(camera_medium_))
            c["medium"] = camera_medium_;
        return c;
    }

    // How the YAML names a file the pbrt file names (relative to the pbrt file's folder).
    std::string file_name(const std::string& f) const { return prefixed(prefix_, f); }

    std::string top_, prefix_, base_dir_;
    std::vector<std::unique_ptr<Open>> files_;
    Token peek_;
    bool peeked_ = false;
    PbrtSceneText out_;
    GraphicsState gs_;
    std::vector<std::pair<GraphicsState, bool>> stack_;
    std::map<std::string, std::array<Matrix4, 2>> named_cs_;
    double times_[2] = {0, 1};
    bool world_begun_ = false, have_camera_ = false, in_object_ = false;
    size_t object_depth_ = 0;  // the stack's size inside ObjectBegin
    Token camera_type_;
    std::string film_type_, sampler_type_, integrator_type_, filter_type_, camera_medium_;
    Loc film_loc_;
    Params camera_params_, film_params_, sampler_params_, integrator_params_,
        filter_params_;
    Matrix4 camera_from_world_ = Matrix4::identity();
    Matrix4 mirror_ = Matrix4::identity();
    std::map<std::string, YAML::Node> materials_, textures_, media_;
    std::set<std::string> material_names_, defined_;
    YAML::Node lights_{YAML::NodeType::Sequence};
    YAML::Node definitions_{YAML::NodeType::Map};
    YAML::Node objects_root_{YAML::NodeType::Sequence};
    YAML::Node definition_;
    YAML::Node* objects_;
    std::string object_name_;
};

}  // namespace

bool is_pbrt_path(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    return ext == ".pbrt";
}

PbrtSceneText pbrt_scene(const std::string& path, const std::string& file_prefix) {
    return Translator(path, file_prefix).run();
}

}  // namespace snell
