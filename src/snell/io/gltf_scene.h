// A glTF 2.0 file as a whole scene (`snell render model.glb`): the file's geometry and
// materials as one mesh object, its first camera (or the one named), its
// KHR_lights_punctual lights, and the path tracer. The scene is written as snell YAML,
// which the YAML front end then builds: `snell convert` writes the same text, so a glTF
// file and its conversion render the same image.
#pragma once

#include <string>
#include <vector>

namespace snell {

struct GltfSceneText {
    std::string yaml;
    std::vector<std::string> warnings;  // "warning: ..." lines for the user
};

// `mesh_path` is how the YAML names the file (relative to where the YAML will live).
// An empty `camera` picks the file's first camera, or frames the scene's bounds from
// +z when the file has none. Throws SceneError.
GltfSceneText gltf_scene(const std::string& path, const std::string& camera,
                         const std::string& mesh_path);

}  // namespace snell
