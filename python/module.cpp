// The Python module: `import snell`. Scenes load from a file, from YAML text, or from a
// Python dict with the YAML's structure (as Mitsuba's load_dict); Scene.render returns
// the image as a NumPy array (height x width x 3, float32, linear radiance) and the
// AOVs asked for; snell.write writes an array in any format snell writes. Scene errors
// raise snell.SceneError with the file:line:column message; rendering releases the GIL.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <mutex>
#include <string>

#include "snell/image/film.h"
#include "snell/image/image_io.h"
#include "snell/io/scene_error.h"
#include "snell/io/scene_loader.h"
#include "snell/render/renderer.h"
#include "snell/scene/input_error.h"
#include "snell/spectrum/color_space.h"
#include "snell/util/memory_limit.h"
#include "snell/version.h"

namespace py = pybind11;

namespace {

// A Python value as YAML: dicts as mappings, lists and tuples as sequences, the rest as
// scalars (booleans and None spelt as YAML spells them).
void emit(YAML::Emitter& out, const py::handle& v, int depth = 0) {
    // The loader takes 64 levels at most; a dict that holds itself has no end.
    if (depth > 64)
        throw py::value_error(
            "the scene dict nests deeper than 64 levels (or holds itself)");
    if (py::isinstance<py::dict>(v)) {
        out << YAML::BeginMap;
        for (auto item : py::reinterpret_borrow<py::dict>(v)) {
            out << YAML::Key << py::str(item.first).cast<std::string>() << YAML::Value;
            emit(out, item.second, depth + 1);
        }
        out << YAML::EndMap;
    } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
        out << YAML::Flow << YAML::BeginSeq;
        for (auto x : v) emit(out, x, depth + 1);
        out << YAML::EndSeq;
    } else if (py::isinstance<py::bool_>(v)) {
        out << (v.cast<bool>() ? "true" : "false");
    } else if (v.is_none()) {
        out << YAML::Null;
    } else if (py::isinstance<py::int_>(v)) {
        out << v.cast<long long>();
    } else if (py::isinstance<py::float_>(v)) {
        out << YAML::Precision(17) << v.cast<double>();
    } else {
        out << py::str(v).cast<std::string>();
    }
}

struct PyScene {
    std::shared_ptr<snell::Scene> scene;
    bool built = false;  // the accelerators are built (prepare() ran once)
    // One render at a time per scene (renders change its options and camera while the
    // GIL is released).
    std::shared_ptr<std::mutex> busy = std::make_shared<std::mutex>();
};

PyScene wrap(std::unique_ptr<snell::Scene> s) { return PyScene{std::move(s)}; }

py::array_t<float> to_array(const snell::Image& im) {
    py::array_t<float> a({im.height, im.width, 3});
    auto m = a.mutable_unchecked<3>();
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            for (int c = 0; c < 3; ++c) m(y, x, c) = static_cast<float>(im.at(x, y)[c]);
    return a;
}

snell::Image from_array(
    const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
    if (a.ndim() != 3 || a.shape(2) != 3)
        throw py::value_error("expected an array of shape (height, width, 3)");
    snell::Image im(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
    auto m = a.unchecked<3>();
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            im.at(x, y) = snell::Color(m(y, x, 0), m(y, x, 1), m(y, x, 2));
    return im;
}

uint32_t aov_bits(const std::vector<std::string>& names) {
    uint32_t bits = 0;
    for (const std::string& n : names) {
        if (n == "albedo")
            bits |= snell::kAovAlbedo;
        else if (n == "normal")
            bits |= snell::kAovNormal;
        else if (n == "depth")
            bits |= snell::kAovDepth;
        else if (n == "variance")
            bits |= snell::kAovVariance;
        else
            throw py::value_error("unknown AOV '" + n +
                                  "' (expected albedo, normal, depth, variance)");
    }
    return bits;
}

py::object render(PyScene& ps, std::optional<int> spp, std::optional<int> threads,
                  std::optional<int> width, std::optional<int> height,
                  std::optional<uint64_t> seed, std::function<void(double)> progress,
                  std::vector<std::string> aovs) {
    snell::Scene& scene = *ps.scene;
    snell::RenderOptions& o = scene.options;
    // The arguments hold for this render only: the scene's settings come back after it.
    struct Restore {
        snell::RenderOptions& o;
        snell::RenderOptions saved;
        ~Restore() { o = saved; }
    } restore{o, o};
    if (spp) {
        if (*spp < 1) throw py::value_error("spp must be at least 1");
        o.samples = *spp;
        if (*spp > 1) o.antialias_depth = 0;  // as the command line's --samples does
    }
    if (width) o.width = *width;
    if (height) o.height = *height;
    if (o.width < 1 || o.height < 1 || o.width > 65536 || o.height > 65536 ||
        int64_t(o.width) * o.height > snell::kMaxPixels)
        throw py::value_error(
            "the image size must be 1 to 65536 on a side and at most 2^28 pixels");
    if (seed) o.seed = *seed;
    if (threads) {
        if (*threads < 0) throw py::value_error("threads must be 0 (every core) or more");
        o.threads = *threads;
    }
    uint32_t bits = aov_bits(aovs);
    if (bits) o.antialias_depth = 0;
    if (std::string m = snell::over_memory_limit(
            snell::Film::bytes_needed(o.width, o.height, bits), "the film");
        !m.empty())
        throw snell::InputError(m);
    snell::RenderRequest req;
    req.aovs = bits;
    // An exception from the callback must not leave the renderer's loop (its worker
    // thread is still running): it is kept as Python's error state, the render finishes,
    // and it is raised after.
    bool callback_failed = false;
    if (progress)
        req.progress = [&](const snell::Progress& p) {
            if (callback_failed) return;
            py::gil_scoped_acquire gil;
            try {
                progress(p.fraction);
            } catch (py::error_already_set& e) {
                callback_failed = true;
                e.restore();
            }
        };
    snell::Film film;
    {
        py::gil_scoped_release release;
        std::lock_guard lock(*ps.busy);
        // The first render builds the accelerators; later ones only remake the camera
        // for their image size.
        if (!ps.built) {
            if (!scene.prepare())
                throw snell::InputError("unknown accelerator '" + o.accelerator + "'");
            ps.built = true;
        } else {
            scene.set_camera(scene.camera_desc);
        }
        film = snell::render_film(scene, req);
    }
    if (callback_failed) throw py::error_already_set();
    snell::Image pixels = snell::film_image(film, o);
    snell::convert_pixels(&pixels.pixels, o.color_space);  // render.color_space
    py::array_t<float> image = to_array(pixels);
    if (!bits) return image;
    py::dict layers;
    for (const snell::ImageLayer& l : film.aov_layers()) {
        py::array_t<float> a = to_array(l.image);
        if (l.channels.size() == 1)
            a = a[py::make_tuple(py::ellipsis(), 0)].cast<py::array_t<float>>();
        layers[py::str(l.name)] = a;
    }
    return py::make_tuple(image, layers);
}

}  // namespace

PYBIND11_MODULE(snell, m) {
    m.doc() = "snell: the ray tracer of the chapter and a physically based renderer";
    m.attr("__version__") = SNELL_VERSION;
    static py::exception<snell::InputError> scene_error(m, "SceneError",
                                                        PyExc_ValueError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const snell::InputError& e) {
            PyErr_SetString(scene_error.ptr(), e.what());
        }
    });

    py::class_<PyScene>(m, "Scene", "a loaded scene, ready to render")
        .def_property_readonly("width",
                               [](const PyScene& s) { return s.scene->options.width; })
        .def_property_readonly("height",
                               [](const PyScene& s) { return s.scene->options.height; })
        .def_property_readonly(
            "integrator", [](const PyScene& s) { return s.scene->options.integrator; })
        .def_property_readonly("samples",
                               [](const PyScene& s) { return s.scene->options.samples; })
        .def(
            "render", &render, py::arg("spp") = py::none(),
            py::arg("threads") = py::none(), py::arg("width") = py::none(),
            py::arg("height") = py::none(), py::arg("seed") = py::none(),
            py::arg("progress") = nullptr, py::arg("aovs") = std::vector<std::string>{},
            "Renders the scene: an array (height, width, 3) of float32 linear radiance; "
            "with aovs (albedo, normal, depth, variance) a tuple (image, {name: array}). "
            "progress(fraction) is called about five times a second. The same scene and "
            "seed give the same array on any thread count.");

    m.def(
        "load",
        [](const std::string& path, const std::string& camera) {
            return wrap(snell::load_scene_file(path, snell::LoadOptions{camera}));
        },
        py::arg("path"), py::arg("camera") = "",
        "Loads a scene file: snell YAML, or a glTF 2.0 file (.gltf, .glb) as a whole "
        "scene, whose camera `camera` names (default: its first).");
    m.def(
        "load_string",
        [](const std::string& text, const std::string& name, const std::string& dir) {
            return wrap(snell::load_scene_string(text, name, dir));
        },
        py::arg("text"), py::arg("name") = "scene.yaml", py::arg("dir") = ".",
        "Loads a scene from YAML text; `name` appears in messages, relative paths start "
        "at `dir`.");
    m.def(
        "load_dict",
        [](const py::dict& d, const std::string& dir) {
            YAML::Emitter out;
            emit(out, d);
            return wrap(snell::load_scene_string(out.c_str(), "dict", dir));
        },
        py::arg("scene"), py::arg("dir") = ".",
        "Loads a scene from a dict with the YAML format's structure.");
    m.def(
        "read",
        [](const std::string& path) {
            snell::Image im;
            {
                py::gil_scoped_release release;
                im = snell::read_image(path);
            }
            return to_array(im);
        },
        py::arg("path"), "Reads an image (EXR, PFM, PNG, JPEG, HDR) as linear radiance.");
    m.def(
        "write",
        [](const std::string& path,
           const py::array_t<float, py::array::c_style | py::array::forcecast>& image) {
            snell::Image im = from_array(image);
            py::gil_scoped_release release;
            snell::write_image(im, path);
        },
        py::arg("path"), py::arg("image"),
        "Writes an array (height, width, 3) of linear radiance: .exr, .pfm, .png, .ppm.");
}
