// Scene files (docs/scene-format.md): YAML read with the location of every value, checked
// key by key, and built into a render-time Scene. Every mistake throws SceneError with
// `file:line:column: error: ...`; nothing is built from a scene with an error.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "snell/scene/scene.h"

namespace snell {

struct LoadOptions {
    std::string camera;  // a glTF file's camera by name ("" : its first)
};

// Names of the light types (`lights: [{type: ...}]`), from the loader's table.
std::vector<std::string> light_type_names();

// Whether `path` names a glTF file (.gltf or .glb), which loads as a whole scene.
bool is_gltf_path(const std::string& path);

// The scene in `path`: snell YAML, or a glTF 2.0 file (io/gltf_scene.h). Its name (for
// the default output) is the file's stem.
std::unique_ptr<Scene> load_scene_file(const std::string& path,
                                       const LoadOptions& options = {});

// A scene given as text; `display_name` appears in messages, relative paths start at
// `base_dir`.
std::unique_ptr<Scene> load_scene_string(const std::string& text,
                                         const std::string& display_name,
                                         const std::string& base_dir);

// The built-in demo (scenes/whitted.yaml, compiled in).
const std::string& demo_scene_text();

}  // namespace snell
