#include "snell/io/scene_loader.h"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "snell/camera/lens_system.h"
#include "snell/image/film.h"
#include "snell/image/filter.h"
#include "snell/image/image_io.h"
#include "snell/image/tonemap.h"
#include "snell/integrators/integrator.h"
#include "snell/io/gltf_scene.h"
#include "snell/io/mitsuba_scene.h"
#include "snell/io/object_builder.h"
#include "snell/io/params.h"
#include "snell/io/pbrt_scene.h"
#include "snell/io/vdb_reader.h"
#include "snell/io/vol_reader.h"
#include "snell/lights/light_sampler.h"
#include "snell/media/cloud.h"
#include "snell/sampling/sampler.h"
#include "snell/spectrum/color_space.h"
#include "snell/spectrum/spectrum.h"
#include "snell/spectrum/white_balance.h"
#include "snell/util/memory_limit.h"

namespace snell {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxIncludeDepth = 32;

const std::vector<std::string> kTopKeys = {"version",   "image",  "camera",      "render",
                                           "materials", "media",  "definitions", "lights",
                                           "objects",   "include"};

YAML::Node parse_yaml(const std::string& text, const std::string& display_name) {
    auto error = [&](const YAML::Exception& e, const std::string& msg) {
        return SceneError(display_name, e.mark.is_null() ? 0 : e.mark.line + 1,
                          e.mark.is_null() ? 0 : e.mark.column + 1, msg);
    };
    try {
        return YAML::Load(text);
    } catch (const YAML::DeepRecursion& e) {
        // yaml-cpp's depth guard stops its recursive parser before the stack overflows.
        throw error(e, "the input nests too deeply (more than " +
                           std::to_string(e.depth()) + " levels of lists and mappings)");
    } catch (const YAML::Exception& e) {
        throw error(e, "invalid YAML: " + e.msg);
    }
}

// Gathers every file's blocks in merge order (includes first), then builds the scene.
class Loader {
  public:
    explicit Loader(Scene* scene) : scene_(scene), objects_(scene) {}

    void add_file(const Source& src, const YAML::Node& root, bool top, int depth) {
        if (!root.IsDefined() || root.IsNull())
            throw SceneError(src.file, 1, 1,
                             "the scene is empty: expected a mapping with "
                             "'version: 1'");
        Params p(src, root, "scene");
        YAML::Node version = p.get("version");
        if (!version.IsDefined()) {
            if (top)
                p.fail("missing required key 'version' (this format is 'version: 1')");
        } else if (read_integer(src, version, "version") != 1) {
            fail_at(src, version,
                    "unsupported version " + describe(version) +
                        ": this snell reads version 1");
        }
        if (YAML::Node inc = p.get("include"); inc.IsDefined()) {
            if (!inc.IsSequence() && !inc.IsScalar())
                fail_at(src, inc,
                        "include: expected a list of file names, found " + describe(inc));
            std::vector<YAML::Node> items;
            if (inc.IsScalar())
                items.push_back(inc);
            else
                for (const auto& i : inc) items.push_back(i);
            for (const YAML::Node& item : items) include(src, item, depth);
        }
        for (const char* block : {"image", "camera", "render", "media"})
            if (YAML::Node n = p.get(block); n.IsDefined())
                blocks_[block].push_back({src, n});
        if (YAML::Node n = p.get("materials"); n.IsDefined())
            objects_.add_named(src, n, /*definitions=*/false);
        if (YAML::Node n = p.get("definitions"); n.IsDefined())
            objects_.add_named(src, n, /*definitions=*/true);
        for (const char* list : {"lights", "objects"})
            if (YAML::Node n = p.get(list); n.IsDefined()) {
                if (!n.IsSequence())
                    fail_at(
                        src, n,
                        std::string(list) + ": expected a list, found " + describe(n));
                lists_[list].push_back({src, n});
            }
        p.finish();
    }

    void build() {
        read_image();
        read_render();
        read_media();
        read_camera();
        objects_.build_materials();
        for (const auto& [src, list] : lists_["lights"])
            for (const auto& l : list) scene_->lights.push_back(read_light(src, l));
        for (const auto& [src, list] : lists_["objects"])
            for (const auto& o : list) objects_.count(src, o);
        for (const auto& [src, list] : lists_["objects"])
            for (const auto& o : list) objects_.build(src, o);
        if (std::string why = resolve_spectral(scene_->options, *scene_);
            !why.empty() && spectral_node_.IsDefined())
            fail_at(spectral_src_, spectral_node_, why);
    }

  private:
    void include(const Source& from, const YAML::Node& item, int depth) {
        if (!item.IsScalar())
            fail_at(from, item, "include: expected a file name, found " + describe(item));
        if (depth >= kMaxIncludeDepth)
            fail_at(from, item, "includes nest deeper than 32 files");
        fs::path path = fs::path(from.dir) / item.Scalar();
        std::error_code ec;
        fs::path canon = fs::weakly_canonical(path, ec);
        for (const auto& open : include_stack_)
            if (open == canon)
                fail_at(from, item,
                        "include loop: '" + item.Scalar() + "' includes itself");
        std::ifstream in(path);
        if (!in) fail_at(from, item, "cannot read included file '" + path.string() + "'");
        std::stringstream ss;
        ss << in.rdbuf();
        Source src{path.string(), path.parent_path().string()};
        include_stack_.push_back(canon);
        add_file(src, parse_yaml(ss.str(), src.file), false, depth + 1);
        include_stack_.pop_back();
    }

  public:
    std::vector<fs::path> include_stack_;

  private:
    void read_image() {
        RenderOptions& o = scene_->options;
        // A crop window: the last file's that gives one, applied to the final size.
        struct Crop {
            Source src;
            YAML::Node node;
            bool pixels;
        };
        std::optional<Crop> crop;
        for (const auto& [src, node] : blocks_["image"]) {
            Params p(src, node, "image");
            o.width = static_cast<int>(p.integer("width", o.width, 1, kMaxImageSide));
            o.height = static_cast<int>(p.integer("height", o.height, 1, kMaxImageSide));
            YAML::Node cn = p.get("crop"), pn = p.get("crop_pixels");
            if (cn.IsDefined() && pn.IsDefined())
                p.fail("crop_pixels", "give either 'crop' or 'crop_pixels', not both");
            if (cn.IsDefined()) crop = Crop{src, cn, false};
            if (pn.IsDefined()) crop = Crop{src, pn, true};
            if (int64_t(o.width) * o.height > kMaxPixels)
                p.fail("an image of " + std::to_string(o.width) + "x" +
                       std::to_string(o.height) + " pixels is larger than the limit of " +
                       std::to_string(kMaxPixels) + " pixels");
            if (std::string m =
                    over_memory_limit(Film::bytes_needed(o.width, o.height, 0),
                                      "an image of " + std::to_string(o.width) + "x" +
                                          std::to_string(o.height) + " pixels");
                !m.empty())
                p.fail(m);
            p.finish();
        }
        if (crop) apply_crop(crop->src, crop->node, crop->pixels, &o);
    }

    // image.crop: [x0, x1, y0, y1] as fractions of the image (pbrt-v4's cropwindow,
    // whose pixels it finds as pbrt-v4 does: ceil(size * fraction) in single precision,
    // so that a pbrt scene's crop is pbrt's to the pixel); image.crop_pixels: the same
    // as pixel bounds, x1 and y1 past the last pixel (pbrt-v4's pixelbounds).
    void apply_crop(const Source& src, const YAML::Node& n, bool pixels,
                    RenderOptions* o) {
        const char* key = pixels ? "image.crop_pixels" : "image.crop";
        if (!n.IsSequence() || n.size() != 4)
            fail_at(
                src, n,
                std::string(key) + ": expected [x0, x1, y0, y1], found " + describe(n));
        int b[4];
        const int size[4] = {o->width, o->width, o->height, o->height};
        for (int i = 0; i < 4; ++i) {
            if (pixels) {
                long long v = read_integer(src, n[i], key);
                if (v < 0 || v > size[i])
                    fail_at(src, n[i],
                            std::string(key) + ": expected a pixel bound from 0 to " +
                                std::to_string(size[i]) + ", found " + std::to_string(v));
                b[i] = static_cast<int>(v);
            } else {
                double f = read_number(src, n[i], key);
                if (!(f >= 0 && f <= 1))
                    fail_at(src, n[i],
                            std::string(key) + ": expected a fraction of the image in " +
                                "[0, 1], found " + describe(n[i]));
                b[i] = static_cast<int>(std::ceil(float(size[i]) * float(f)));
            }
        }
        if (!pixels) {  // pbrt-v4 orders each pair
            if (b[0] > b[1]) std::swap(b[0], b[1]);
            if (b[2] > b[3]) std::swap(b[2], b[3]);
        }
        if (!(b[1] > b[0] && b[3] > b[2]))
            fail_at(src, n, std::string(key) + ": the crop window holds no pixel");
        if (b[0] == 0 && b[2] == 0 && b[1] == o->width && b[3] == o->height) return;
        o->crop = {o->width, o->height, b[0], b[2]};
        o->width = b[1] - b[0];
        o->height = b[3] - b[2];
    }

    void read_render() {
        RenderOptions& o = scene_->options;
        for (const auto& [src, node] : blocks_["render"]) {
            Params p(src, node, "render");
            if (p.has("integrator")) {
                o.integrator = p.string("integrator");
                const IntegratorInfo* info = find_integrator(o.integrator);
                std::vector<std::string> names;
                for (const IntegratorInfo& i : integrators()) names.emplace_back(i.name);
                if (!info)
                    p.fail("integrator", "expected one of " + integrator_list() +
                                             ", found '" + o.integrator + "'" +
                                             suggestion(o.integrator, names));
                if (!info->available)
                    p.fail("integrator", "the '" + o.integrator +
                                             "' integrator is not available yet; this "
                                             "snell has: " +
                                             integrator_list());
            }
            o.max_depth = static_cast<int>(p.integer("max_depth", o.max_depth, 0, 1000));
            o.min_strength = p.non_negative("min_strength", o.min_strength);
            o.frame_time = p.positive("frame_time", o.frame_time);
            std::vector<std::string> accels;
            for (const char* a : aggregate_names()) accels.emplace_back(a);
            o.accelerator = p.choice("accelerator", o.accelerator, accels);
            o.background = p.color("background", o.background);
            o.ambient = p.color("ambient", o.ambient);
            o.samples = static_cast<int>(p.integer("samples", o.samples, 1, 1 << 22));
            o.seed =
                static_cast<uint64_t>(p.integer("seed", static_cast<long long>(o.seed), 0,
                                                std::numeric_limits<long long>::max()));
            o.shadow_cutoff = p.non_negative("shadow_cutoff", o.shadow_cutoff);
            if (o.shadow_cutoff > 1)
                p.fail("shadow_cutoff", "expected a number in [0, 1]");
            auto names = [](auto span) {
                std::vector<std::string> v;
                for (const char* n : span) v.emplace_back(n);
                return v;
            };
            if (p.has("sampler"))
                o.sampler = p.choice("sampler", "", names(sampler_names()));
            o.filter = p.choice("filter", o.filter, names(filter_names()));
            if (p.has("filter_radius")) o.filter_radius = p.positive("filter_radius");
            if (p.has("clamp")) o.clamp = p.positive("clamp");
            o.light_sampler =
                p.choice("light_sampler", o.light_sampler, names(light_sampler_names()));
            o.rr_depth = static_cast<int>(p.integer("rr_depth", o.rr_depth, 1, 1000000));
            o.photons = p.integer("photons", o.photons, 1, int64_t(1) << 32);
            if (p.has("photon_radius")) o.photon_radius = p.positive("photon_radius");
            o.strategy = p.choice("strategy", o.strategy, {"mis", "light", "bsdf"});
            if (YAML::Node aa = p.get("antialias"); aa.IsDefined()) {
                Params q(src, aa, "render.antialias");
                o.antialias_depth = static_cast<int>(q.integer("depth", 3, 0, 6));
                o.antialias_threshold =
                    q.number_in("threshold", o.antialias_threshold, 0, 3);
                q.finish();
                if (o.antialias_depth > 0 && o.samples > 1 && o.integrator == "whitted")
                    p.fail(
                        "antialias",
                        "render.antialias chooses each pixel's rays itself, so it needs "
                        "samples: 1 (it is " +
                            std::to_string(o.samples) + ")");
            }
            o.exposure = p.number_in("exposure", o.exposure, -64, 64);
            o.tonemap = p.choice("tonemap", o.tonemap, names(tonemap_names()));
            o.terminator_offset =
                p.choice("shadow_terminator", o.terminator_offset ? "offset" : "none",
                         {"offset", "none"}) == "offset";
            o.regularize = p.boolean("regularize", o.regularize);
            if (YAML::Node sp = p.get("spectral"); sp.IsDefined()) {
                o.spectral = p.boolean("spectral", false);
                scene_->spectral_asked = true;
                spectral_src_ = src, spectral_node_ = sp;
            }
            o.color_space =
                p.choice("color_space", o.color_space, {"srgb", "rec2020", "acescg"});
            if (YAML::Node wb = p.get("white_balance"); wb.IsDefined()) {
                std::string error;
                o.white_balance = wb.IsScalar() ? wb.Scalar() : "";
                if (!wb.IsScalar() || !white_balance_matrix(o.white_balance, &error))
                    p.fail("white_balance",
                           wb.IsScalar() ? error
                                         : "expected a temperature in kelvin or an "
                                           "illuminant's name, found " +
                                               describe(wb));
            }
            p.finish();
        }
    }

    void read_camera() {
        CameraDesc& c = scene_->camera_desc;
        bool have_pos = false, have_look = false, have_focus = false;
        const auto& blocks = blocks_["camera"];
        if (blocks.empty())
            throw SceneError(top_file_, 0, 0,
                             "the scene has no camera: expected 'camera:' with "
                             "position and look_at");
        Source last_src, keys_src, lens_src;
        YAML::Node last, keys_node, lens_node;
        bool have_keys = false, realistic = false, have_lens = false;
        std::vector<double> lens_rows;
        double stop_mm = 1, film_mm = 35;  // pbrt-v4's defaults
        ApertureMask aperture;
        std::string lens_key;  // a realistic camera's key, if one is given
        Source lens_key_src;
        YAML::Node lens_key_node;
        for (const auto& [src, node] : blocks) {
            Params p(src, node, "camera");
            if (p.has("position")) c.position = p.point("position"), have_pos = true;
            if (p.has("look_at")) c.look_at = p.point("look_at"), have_look = true;
            c.up = p.vector("up", c.up);
            c.fov = p.number("fov", c.fov);
            if (!(c.fov > 0 && c.fov < 180))
                p.fail("fov",
                       "expected a full horizontal field of view in (0, 180) degrees, "
                       "found " +
                           describe(p.get("fov")));
            c.near = p.non_negative("near", c.near);
            std::string shape = p.choice(
                "near_shape", c.near_shape == NearShape::kPlane ? "plane" : "sphere",
                {"sphere", "plane"});
            c.near_shape = shape == "plane" ? NearShape::kPlane : NearShape::kSphere;
            c.aperture = p.non_negative("aperture", c.aperture);
            const char* before = realistic                                ? "realistic"
                                 : c.orthographic                         ? "orthographic"
                                 : c.spherical != SphericalMapping::kNone ? "spherical"
                                                                          : "perspective";
            std::string projection =
                p.choice("projection", before,
                         {"perspective", "orthographic", "realistic", "spherical"});
            c.orthographic = projection == "orthographic";
            realistic = projection == "realistic";
            if (projection == "spherical") {
                std::string m =
                    p.choice("mapping",
                             c.spherical == SphericalMapping::kEqualArea ? "equal_area"
                                                                         : "equirect",
                             {"equirect", "equal_area"});
                c.spherical = m == "equal_area" ? SphericalMapping::kEqualArea
                                                : SphericalMapping::kEquirect;
                if (c.aperture > 0)
                    p.fail("aperture", "a spherical camera has no lens (aperture 0)");
            } else {
                c.spherical = SphericalMapping::kNone;
            }
            if (p.has("view_width")) c.view_width = p.positive("view_width");
            if (c.orthographic && c.aperture > 0)
                p.fail("aperture", "an orthographic camera has no lens (aperture 0)");
            if (YAML::Node l = p.get("lens"); l.IsDefined()) {
                lens_src = src, lens_node = l, have_lens = true;
                lens_rows.clear();
                if (l.IsScalar()) {
                    fs::path path = fs::path(src.dir) / l.Scalar();
                    if (std::string why = read_lens_file(path.string(), &lens_rows);
                        !why.empty())
                        fail_at(src, l, "camera.lens: '" + path.string() + "': " + why);
                } else if (l.IsSequence()) {
                    for (const YAML::Node& v : l)
                        lens_rows.push_back(read_number(src, v, "camera.lens"));
                } else {
                    fail_at(src, l,
                            "camera.lens: expected a lens file or a list of numbers "
                            "(rows of radius, thickness, index, aperture), found " +
                                describe(l));
                }
            }
            if (YAML::Node a = p.get("aperture_shape"); a.IsDefined()) {
                std::string name = p.string("aperture_shape");
                aperture = ApertureMask::builtin(name);
                if (aperture.empty()) {
                    // An image: its grey levels (the mean of its channels).
                    fs::path path = fs::path(src.dir) / name;
                    Image im;
                    try {
                        im = snell::read_image(path.string());
                    } catch (const std::exception& e) {
                        fail_at(src, a,
                                "camera.aperture_shape: expected gaussian, square, "
                                "pentagon, star or an image file; '" +
                                    path.string() + "': " + e.what());
                    }
                    std::vector<float> grey;
                    for (const Color& c : im.pixels) grey.push_back(float(c.average()));
                    aperture = ApertureMask::from_image(im.width, im.height, grey);
                    if (aperture.empty())
                        fail_at(src, a,
                                "camera.aperture_shape: the image '" + path.string() +
                                    "' is black: no light would pass");
                }
            }
            for (const char* k :
                 {"lens", "aperture_shape", "aperture_diameter", "film_diagonal"})
                if (p.has(k)) lens_key = k, lens_key_src = src, lens_key_node = node;
            stop_mm = p.positive("aperture_diameter", stop_mm);
            film_mm = p.positive("film_diagonal", film_mm);
            if (p.has("focus_distance"))
                c.focus_distance = p.positive("focus_distance"), have_focus = true;
            if (YAML::Node sh = p.get("shutter"); sh.IsDefined()) {
                if (!sh.IsSequence() || sh.size() != 2)
                    fail_at(
                        src, sh,
                        "camera.shutter: expected [open, close], found " + describe(sh));
                c.shutter_open = read_number(src, sh[0], "camera.shutter");
                c.shutter_close = read_number(src, sh[1], "camera.shutter");
                if (c.shutter_close < c.shutter_open)
                    fail_at(src, sh,
                            "camera.shutter: the shutter closes before it opens");
            }
            YAML::Node keys = p.get("keyframes");
            if (YAML::Node mn = p.get("medium"); mn.IsDefined()) {
                std::string name = p.string("medium");
                scene_->camera_medium = scene_->find_medium(name);
                if (!scene_->camera_medium)
                    fail_at(src, mn,
                            "camera.medium: no medium named '" + name +
                                "' (media: defines them)");
            }
            p.finish();
            last_src = src;
            last = node;
            if (keys.IsDefined()) {
                keys_src = src;
                keys_node = keys;
                have_keys = true;
            }
        }
        if (!have_pos) fail_at(last_src, last, "camera: missing required key 'position'");
        if (!have_look) fail_at(last_src, last, "camera: missing required key 'look_at'");
        Vector3 n = c.look_at - c.position;
        if (!(length(n) > 0))
            fail_at(last_src, last,
                    "camera: look_at equals position, so there is no view direction");
        if (!(length(c.up) > 0)) fail_at(last_src, last, "camera: up is the zero vector");
        if (length(cross(normalize(n), normalize(c.up))) < 1e-9)
            fail_at(last_src, last,
                    "camera: up is parallel to the view direction (look_at - "
                    "position), so the image has no orientation");
        if (!realistic && !lens_key.empty())
            scene_->warnings.push_back(warning_at(
                lens_key_src, lens_key_node[lens_key],
                "camera." + lens_key +
                    " is a realistic camera's (projection: realistic); ignored"));
        if (realistic) {
            if (!have_lens)
                fail_at(last_src, last,
                        "camera: a realistic camera needs 'lens' (a lens file or its "
                        "rows)");
            if (c.aperture > 0)
                fail_at(last_src, last,
                        "camera: a realistic camera's aperture is its lens's stop "
                        "(aperture_diameter, in millimetres), not 'aperture'");
            double focus =
                have_focus ? c.focus_distance : distance(c.look_at, c.position);
            std::string why;
            bool clamped = false;
            auto lens = std::make_shared<LensSystem>(LensSystem::make(
                lens_rows, stop_mm, film_mm, focus, &why, &clamped, std::move(aperture)));
            if (!why.empty()) fail_at(lens_src, lens_node, "camera.lens: " + why);
            if (clamped)
                scene_->warnings.push_back(
                    warning_at(lens_src, lens_node,
                               "camera.aperture_diameter is wider than the lens's "
                               "stop; the stop's own is used"));
            c.lens = lens;
        }
        if (have_keys) read_camera_path(keys_src, keys_node);
    }

    // media: {NAME: {type: homogeneous, sigma_a, sigma_s, scale, g, Le}, ...}; a later
    // file's medium of the same name replaces an earlier one.
    void read_media() {
        for (const auto& [src, node] : blocks_["media"]) {
            if (!node.IsMap())
                fail_at(src, node,
                        "media: expected a mapping of names to media, found " +
                            describe(node));
            for (auto it = node.begin(); it != node.end(); ++it) {
                if (!it->first.IsScalar())
                    fail_at(
                        src, it->first,
                        "media: expected a medium's name, found " + describe(it->first));
                std::string name = it->first.Scalar();
                YAML::Node v = it->second;
                Params p(src, v, "medium '" + name + "'");
                std::string type =
                    p.choice("type", "homogeneous", {"homogeneous", "grid", "cloud"});
                Color sa = p.color("sigma_a", Color(0)),
                      ss = p.color("sigma_s", Color(0));
                double scale = p.non_negative("scale", 1);
                double g = p.number_in("g", 0, -0.999, 0.999);
                Color le = p.color("Le", Color(0));  // colours are never negative
                std::shared_ptr<DensityGrid> grid;
                int majorant_cells = 16;
                if (type == "cloud") {
                    grid = bake_cloud(src, p);
                    majorant_cells =
                        static_cast<int>(p.integer("majorant_cells", 16, 1, 256));
                } else if (type == "grid") {
                    grid = read_density_grid(src, p);
                    majorant_cells =
                        static_cast<int>(p.integer("majorant_cells", 16, 1, 256));
                }
                p.finish();
                auto m = std::make_unique<Medium>(name, sa * scale, ss * scale, g, le,
                                                  grid, majorant_cells);
                auto& media = scene_->media;
                auto old = std::find_if(media.begin(), media.end(),
                                        [&](const auto& x) { return x->name() == name; });
                if (old != media.end())
                    *old = std::move(m);
                else
                    media.push_back(std::move(m));
            }
        }
    }

    // A grid's box `min` to `max` (each coordinate of max above min's), `def` when both
    // are absent and a default is given.
    Bounds3 read_box(Params& p, const Bounds3* def = nullptr) {
        Point3 lo = def && !p.has("min") ? def->lo : p.point("min"),
               hi = def && !p.has("max") ? def->hi : p.point("max");
        if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z))
            p.fail("max", "expected a box: every coordinate of max above min's");
        Bounds3 box(lo);
        box.extend(hi);
        return box;
    }

    // A grid's `resolution: [nx, ny, nz]`, each from lo to hi points.
    void read_resolution(const Source& src, const YAML::Node& res, int lo, int hi,
                         int n[3]) {
        if (!res.IsSequence() || res.size() != 3)
            fail_at(src, res,
                    "resolution: expected [nx, ny, nz], found " + describe(res));
        for (int a = 0; a < 3; ++a) {
            long long v = read_integer(src, res[a], "resolution");
            if (v < lo || v > hi)
                fail_at(src, res[a],
                        "resolution: expected " + std::to_string(lo) + " to " +
                            std::to_string(hi) + " points per axis");
            n[a] = static_cast<int>(v);
        }
    }

    // pbrt-v4's cloud: its procedural density baked at `resolution` points over the box
    // `min` to `max` of the cloud's own space (default the unit cube, pbrt-v4's p0 and
    // p1), which `transform` places in the world.
    std::shared_ptr<DensityGrid> bake_cloud(const Source& src, Params& p) {
        CloudParams c;
        c.density = p.non_negative("density", c.density);
        c.wispiness = p.non_negative("wispiness", c.wispiness);
        c.frequency = p.non_negative("frequency", c.frequency);
        Bounds3 unit(Point3(0, 0, 0));
        unit.extend(Point3(1, 1, 1));
        Bounds3 box = read_box(p, &unit);
        int n[3] = {96, 96, 96};
        if (YAML::Node res = p.get("resolution"); res.IsDefined())
            read_resolution(src, res, 2, 1024, n);
        uint64_t count = uint64_t(n[0]) * n[1] * n[2];
        // Each point costs 13 evaluations of noise as well as its 4 bytes: the bake is
        // charged 256 bytes a point, so that the memory limit also bounds its time
        // (16.8 million points, 256^3, under a 4 GiB limit; a small limit, as under
        // the fuzzers, keeps a bake to a fraction of a second).
        if (std::string m =
                over_memory_limit(count * 256, "a cloud's grid (256 bytes a point)");
            !m.empty())
            p.fail("resolution", m);
        Transform xf;
        if (YAML::Node t = p.get("transform"); t.IsDefined())
            xf = objects_.read_transform(src, t);
        return std::make_shared<DensityGrid>(cloud_grid(c, box, xf, n[0], n[1], n[2]));
    }

    // A grid's `transform`, from the grid's space (its box's) to the world, before the
    // placement the grid already has (an OpenVDB file's own).
    void read_grid_transform(const Source& src, Params& p, DensityGrid* grid) {
        if (YAML::Node t = p.get("transform"); t.IsDefined())
            grid->grid_from_world =
                grid->grid_from_world * objects_.read_transform(src, t).inverse();
    }

    // A grid medium's density: `resolution: [nx, ny, nz]` points spanning the box `min`
    // to `max`, from `density: [...]` (x fastest) or `file:` (raw little-endian float32).
    std::shared_ptr<DensityGrid> read_density_grid(const Source& src, Params& p) {
        auto grid = std::make_shared<DensityGrid>();
        if (p.has("file")) {
            std::string file = p.string("file");
            std::string ext = fs::path(file).extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
            if (ext == ".vdb") {
                // An OpenVDB file places and sizes its own grid.
                for (const char* k : {"min", "max", "resolution", "density"})
                    if (p.has(k))
                        p.fail(k, std::string("a .vdb file gives the grid's box and "
                                              "resolution itself; remove '") +
                                      k + "'");
                std::string name = p.string("grid", "");
                fs::path path = fs::path(src.dir) / file;
                uint64_t max_voxels = memory_limit() / sizeof(float);
                std::string why =
                    read_vdb_density(path.string(), name, max_voxels, grid.get());
                if (!why.empty()) p.fail("file", "'" + path.string() + "': " + why);
                if (p.has("layout"))
                    p.fail("layout",
                           "a .vdb file's values sit at its voxels' centres; "
                           "remove 'layout'");
                read_grid_transform(src, p, grid.get());
                return grid;
            }
            if (ext == ".vol") {
                // A Mitsuba volume gives its resolution and a box, which `min` and
                // `max` may replace (Mitsuba 3 puts the grid in the unit cube unless
                // told to use the file's box). Its values sit at the voxels' centres
                // as Mitsuba 3 reads them; `layout: corners` reads them as Mitsuba 0.6
                // did, at points spanning the box.
                for (const char* k : {"resolution", "density"})
                    if (p.has(k))
                        p.fail(k, std::string("a .vol file gives the grid's resolution "
                                              "and values itself; remove '") +
                                      k + "'");
                fs::path path = fs::path(src.dir) / file;
                std::string why = read_mitsuba_vol(
                    path.string(), memory_limit() / sizeof(float), grid.get());
                if (!why.empty()) p.fail("file", "'" + path.string() + "': " + why);
                if (p.has("min") || p.has("max")) grid->box = read_box(p, &grid->box);
                if (p.choice("layout", "voxels", {"corners", "voxels"}) == "corners")
                    grid->layout = DensityGrid::Layout::kCorners;
                read_grid_transform(src, p, grid.get());
                return grid;
            }
        }
        grid->box = read_box(p);
        grid->layout = p.choice("layout", "corners", {"corners", "voxels"}) == "voxels"
                           ? DensityGrid::Layout::kVoxels
                           : DensityGrid::Layout::kCorners;
        read_grid_transform(src, p, grid.get());
        YAML::Node res = p.require("resolution");
        int n[3];
        read_resolution(src, res, 1, 4096, n);
        grid->nx = n[0], grid->ny = n[1], grid->nz = n[2];
        const size_t count = size_t(n[0]) * n[1] * n[2];
        if (std::string m = over_memory_limit(count * sizeof(float), "a density grid");
            !m.empty())
            fail_at(src, res, m);
        YAML::Node list = p.get("density");
        if (p.has("file") == list.IsDefined())
            p.fail("give the density as either 'density: [...]' or 'file:', one of them");
        if (list.IsDefined()) {
            if (!list.IsSequence() || list.size() != count)
                fail_at(src, list,
                        "density: expected " + std::to_string(count) +
                            " numbers (nx * ny * nz), found " + describe(list));
            grid->values.reserve(count);
            for (const YAML::Node& v : list)
                grid->values.push_back(
                    static_cast<float>(read_number(src, v, "density")));
        } else {
            std::string file = p.string("file");
            fs::path path = fs::path(src.dir) / file;
            std::ifstream in(path, std::ios::binary);
            if (!in) p.fail("file", "cannot read density file '" + path.string() + "'");
            grid->values.resize(count);
            in.read(reinterpret_cast<char*>(grid->values.data()),
                    static_cast<std::streamsize>(count * sizeof(float)));
            if (static_cast<size_t>(in.gcount()) != count * sizeof(float))
                p.fail("file", "density file '" + path.string() + "' holds fewer than " +
                                   std::to_string(count) + " float32 values");
            if constexpr (std::endian::native == std::endian::big)
                for (float& f : grid->values)
                    f = std::bit_cast<float>(
                        __builtin_bswap32(std::bit_cast<uint32_t>(f)));
        }
        for (float v : grid->values)
            if (!(v >= 0) || !std::isfinite(v))
                p.fail(list.IsDefined() ? "density" : "file",
                       "expected densities >= 0 and finite");
        grid->max_value = *std::max_element(grid->values.begin(), grid->values.end());
        return grid;
    }

    // camera.keyframes: [{time, position, look_at, up, fov}, ...], times increasing;
    // a key's missing placements are the previous key's (the first key's, the camera's).
    void read_camera_path(const Source& src, const YAML::Node& keys) {
        CameraDesc& c = scene_->camera_desc;
        if (!keys.IsSequence() || keys.size() == 0)
            fail_at(src, keys,
                    "camera.keyframes: expected a list of {time, position, look_at, up, "
                    "fov}, found " +
                        describe(keys));
        CameraDesc::Key prev{0, c.position, c.look_at, c.up, c.fov};
        for (const YAML::Node& k : keys) {
            Params kp(src, k, "camera keyframe");
            CameraDesc::Key key = prev;
            key.time = kp.number("time");
            key.position = kp.point("position", prev.position);
            key.look_at = kp.point("look_at", prev.look_at);
            key.up = kp.vector("up", prev.up);
            key.fov = kp.number("fov", prev.fov);
            kp.finish();
            if (!c.path.empty() && !(key.time > c.path.back().time))
                fail_at(src, k, "camera.keyframes: the times must increase");
            CameraDesc placed = c;
            placed.path.clear();
            placed.position = key.position;
            placed.look_at = key.look_at;
            placed.up = key.up;
            placed.fov = key.fov;
            if (std::string why = camera_problem(placed); !why.empty())
                fail_at(src, k, "camera keyframe: " + why);
            c.path.push_back(key);
            prev = key;
        }
    }

  public:
    // What building one light knows, for its type's factory: its checked parameters,
    // their file, its emission (colour times intensity, as RGB) and attenuation.
    struct LightBuild {
        const Source& src;
        Params& q;
        const Color& e;
        const Attenuation& att;
    };
    // A light type: its name, its factory, and whether it takes the chapter's
    // distance attenuation (lights at a finite distance).
    struct LightType {
        const char* name;
        std::unique_ptr<Light> (Loader::*create)(LightBuild&);
        bool attenuates;
    };
    static const std::vector<LightType>& light_types() {
        static const std::vector<LightType> types = {
            {"point", &Loader::create_point_light, true},
            {"directional", &Loader::create_directional_light, false},
            {"spot", &Loader::create_spot_light, true},
            {"area", &Loader::create_area_light, true},
            {"environment", &Loader::create_environment_light, false},
        };
        return types;
    }
    static const LightType* find_light_type(const std::string& name) {
        return find_named(light_types(), name);
    }
    static std::vector<std::string> light_names() { return names_of(light_types()); }

  private:
    // --- the light types' factories (light_types() names them) ---

    std::unique_ptr<Light> create_point_light(LightBuild& lb) {
        Params& q = lb.q;
        const Color& e = lb.e;
        const Attenuation& att = lb.att;
        return std::make_unique<PointLight>(q.point("position"), e, att);
    }

    std::unique_ptr<Light> create_directional_light(LightBuild& lb) {
        Params& q = lb.q;
        const Color& e = lb.e;
        Vector3 d = q.vector("direction");
        if (!(length(d) > 0)) q.fail("direction", "the direction is the zero vector");
        return std::make_unique<DirectionalLight>(d, e);
    }

    std::unique_ptr<Light> create_spot_light(LightBuild& lb) {
        Params& q = lb.q;
        const Color& e = lb.e;
        const Attenuation& att = lb.att;
        Point3 pos = q.point("position");
        Vector3 d = q.vector("direction");
        if (!(length(d) > 0)) q.fail("direction", "the direction is the zero vector");
        double angle = q.positive("angle", 30);
        if (angle >= 180)
            q.fail("angle", "expected a cone half-angle in (0, 180) degrees");
        double inner = -1;
        if (q.has("inner_angle")) {
            if (q.has("falloff"))
                q.fail("falloff", "give either 'falloff' or 'inner_angle', not both");
            inner = q.non_negative("inner_angle", 0);
            if (inner > angle)
                q.fail("inner_angle",
                       "expected an inner half-angle no larger than "
                       "'angle'");
        }
        return std::make_unique<SpotLight>(
            pos, d, angle, inner >= 0 ? 0 : q.non_negative("falloff", 5), e, att, inner);
    }

    std::unique_ptr<Light> create_area_light(LightBuild& lb) {
        Params& q = lb.q;
        const Color& e = lb.e;
        const Attenuation& att = lb.att;
        Point3 corner = q.point("corner");
        Vector3 u = q.vector("u"), v = q.vector("v");
        if (!(length(cross(u, v)) > 0)) q.fail("v", "u and v span no area");
        int samples = static_cast<int>(q.integer("samples", 16, 1, 4096));
        bool two_sided = q.boolean("two_sided", false);
        return std::make_unique<AreaLight>(corner, u, v, e, samples, att, two_sided);
    }

    std::unique_ptr<Light> create_environment_light(LightBuild& lb) {
        const Source& src = lb.src;
        Params& q = lb.q;
        const Color& e = lb.e;
        std::shared_ptr<const Image> image;
        if (YAML::Node f = q.get("file"); f.IsDefined()) {
            fs::path path = fs::path(src.dir) / q.string("file");
            std::error_code ec;
            if (!fs::is_regular_file(path, ec))
                fail_at(src, f,
                        "environment.file: cannot read '" + path.string() +
                            "': no such file");
            try {
                image = std::make_shared<Image>(snell::read_image(path.string()));
            } catch (const ImageError& err) {
                fail_at(src, f, std::string("environment.file: ") + err.what());
            }
            if (image->width == 0 || image->height == 0)
                fail_at(src, f, "environment.file: the image has no pixels");
        }
        double rot = q.number("rotate_y", 0);
        EnvMapping mapping =
            q.choice("mapping", "equirect", {"equirect", "equal_area"}) == "equal_area"
                ? EnvMapping::kEqualArea
                : EnvMapping::kEquirect;
        if (mapping == EnvMapping::kEqualArea && image && image->width != image->height)
            q.fail("mapping", "an equal-area map is a square image, not " +
                                  std::to_string(image->width) + "x" +
                                  std::to_string(image->height));
        // The map's orientation: rotate_y, then the transform (its linear part,
        // which must keep angles: a rotation, a reflection, a uniform scale).
        Transform xf = Transform::rotate(rot, Vector3(0, 1, 0));
        if (YAML::Node t = q.get("transform"); t.IsDefined()) {
            Transform m = objects_.read_transform(src, t);
            if (!keeps_angles(m.matrix()))
                fail_at(src, t,
                        "environment.transform: expected a rotation (with a "
                        "reflection or a uniform scale at most): it must keep "
                        "angles between directions");
            xf = m * xf;
        }
        return std::make_unique<EnvironmentLight>(e, image, xf, mapping);
    }

    std::unique_ptr<Light> read_light(const Source& src, const YAML::Node& node) {
        Params p(src, node, "light");
        std::string type = p.choice("type", "", light_names());
        Params q(src, node, type + " light");
        q.has("type");
        Color e = q.color("color", Color(1)) * q.non_negative("intensity", 1);
        SpectrumPtr spectrum;
        Color tint = e;
        if (YAML::Node sn = q.get("spectrum"); sn.IsDefined()) {
            std::string error;
            spectrum = named_light_spectrum(q.string("spectrum"), &error);
            if (!spectrum) fail_at(src, sn, "spectrum: " + error);
            if (type == "environment" && q.has("file"))
                fail_at(src, sn,
                        "spectrum: an environment map's texels are RGB; give 'spectrum' "
                        "to a constant environment");
            // In RGB the light is its spectrum's sRGB (at luminance 1) times the tint.
            e = tint * (xyz_to_rgb(ColorSpace::kSrgb) * spectrum_to_xyz(*spectrum));
            scene_->spectral_used = true;
        }
        bool transport = integrator_uses_light_transport(scene_->options.integrator);
        Attenuation att;
        std::string attenuation_error;
        if (find_light_type(type)->attenuates) {
            if (YAML::Node a = q.get("attenuation"); a.IsDefined()) {
                Vector3 v = read_vector(src, a, type + " light.attenuation");
                if (v.x < 0 || v.y < 0 || v.z < 0 || (v.x == 0 && v.y == 0 && v.z == 0))
                    fail_at(
                        src, a,
                        "attenuation: expected [constant, linear, quadratic] >= 0, not "
                        "all zero");
                att = {v.x, v.y, v.z};
                // Light transport falls off with the inverse square of distance; the
                // chapter's attenuation belongs to its local model only.
                std::string msg =
                    "attenuation: the physically based integrators use the inverse-"
                    "square law; 'attenuation' belongs to the chapter's local model "
                    "(the whitted integrator): remove it or render with --integrator "
                    "whitted";
                if (transport) fail_at(src, a, msg);
                attenuation_error = SceneError::format(src.file, a.Mark().line + 1,
                                                       a.Mark().column + 1, msg);
            }
        }
        LightBuild build{src, q, e, att};
        std::unique_ptr<Light> light = (this->*find_light_type(type)->create)(build);
        light->local_model_only = attenuation_error;
        if (spectrum) light->set_spectrum(spectrum, tint, e);
        q.finish();
        return light;
    }

  public:
    std::string top_file_;

  private:
    Scene* scene_;
    ObjectBuilder objects_;
    std::map<std::string, std::vector<std::pair<Source, YAML::Node>>> blocks_, lists_;
    Source spectral_src_;  // where render.spectral was set, if it was
    YAML::Node spectral_node_;
};

std::unique_ptr<Scene> load(const std::string& text, const std::string& display_name,
                            const std::string& base_dir, const std::string& canonical) {
    auto scene = std::make_unique<Scene>();
    scene->name = fs::path(display_name).stem().string();
    Loader loader(scene.get());
    loader.top_file_ = display_name;
    if (!canonical.empty()) loader.include_stack_.push_back(canonical);
    loader.add_file({display_name, base_dir}, parse_yaml(text, display_name), true, 0);
    loader.build();
    return scene;
}

// The scene another format's file (at `path`) was translated into: built from its YAML,
// with what the YAML front end finds there (errors and warnings) moved by `sources` to
// the place in the file it came from, after the translation's own warnings.
std::unique_ptr<Scene> load_translated(const std::string& path, const std::string& yaml,
                                       const std::vector<std::string>& warnings,
                                       const yaml_writer::SourceMap& sources) {
    std::unique_ptr<Scene> scene;
    try {
        scene = load(yaml, path, fs::path(path).parent_path().string(), "");
    } catch (const SceneError& e) {
        sources.rethrow(e, yaml, path);
    }
    for (std::string& w : scene->warnings) w = sources.relocate(w, yaml, path);
    scene->warnings.insert(scene->warnings.begin(), warnings.begin(), warnings.end());
    return scene;
}

}  // namespace

std::vector<std::string> light_type_names() { return Loader::light_names(); }

bool is_gltf_path(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    return ext == ".gltf" || ext == ".glb";
}

std::unique_ptr<Scene> load_scene_file(const std::string& path,
                                       const LoadOptions& options) {
    if (is_gltf_path(path)) {
        GltfSceneText g =
            gltf_scene(path, options.camera, fs::path(path).filename().string());
        // The YAML's line numbers mean nothing in a glTF file: what the YAML front end
        // finds there is reported against the file alone.
        yaml_writer::SourceMap file_only;
        file_only.file = path;
        return load_translated(path, g.yaml, g.warnings, file_only);
    }
    if (is_mitsuba_path(path)) {
        if (!options.camera.empty())
            throw SceneError(
                path, 0, 0,
                "--camera chooses among a glTF file's cameras; a Mitsuba file "
                "has one <sensor>");
        MitsubaSceneText m = mitsuba_scene(path);
        return load_translated(path, m.yaml, m.warnings, m.sources);
    }
    if (is_pbrt_path(path)) {
        if (!options.camera.empty())
            throw SceneError(
                path, 0, 0,
                "--camera chooses among a glTF file's cameras; a pbrt file has "
                "one 'Camera'");
        PbrtSceneText p = pbrt_scene(path);
        return load_translated(path, p.yaml, p.warnings, p.sources);
    }
    if (!options.camera.empty())
        throw SceneError(path, 0, 0,
                         "--camera chooses among a glTF file's cameras; this is a snell "
                         "scene, whose camera is its 'camera:'");
    std::ifstream in(path);
    if (!in)
        throw SceneError(
            path, 0, 0,
            "cannot read the scene file: " + std::string(std::strerror(errno)));
    std::stringstream ss;
    ss << in.rdbuf();
    std::error_code ec;
    fs::path canon = fs::weakly_canonical(path, ec);
    return load(ss.str(), path, fs::path(path).parent_path().string(), canon.string());
}

std::unique_ptr<Scene> load_scene_string(const std::string& text,
                                         const std::string& display_name,
                                         const std::string& base_dir) {
    return load(text, display_name, base_dir, "");
}

}  // namespace snell
