// A pbrt-v4 scene file (`snell render scene.pbrt`): its tokens, directives and graphics
// state read as pbrt-v4 defines them (pbrt-v4's file format documentation), and
// translated into snell YAML, which the YAML front end then builds, as glTF files are.
// What snell renders differently, or not at all, is named in a warning; what it cannot
// read is a `file:line:column` error of the pbrt file.
//
// pbrt is left-handed: seen through its LookAt, +x is on the right, where snell's camera
// (right-handed, as the chapter's) has it on the left. The translation mirrors the
// whole scene, camera included, through x = 0 unless the camera's own transform already
// mirrors it (the `Scale -1 1 1` that many exported files begin with), so that the
// image is pbrt's.
#pragma once

#include <string>
#include <vector>

#include "snell/io/yaml_writer.h"

namespace snell {

struct PbrtSceneText {
    std::string yaml;
    std::vector<std::string> warnings;  // "file:line:column: warning: ..."
    yaml_writer::SourceMap sources;     // the directive each part of `yaml` came from
};

bool is_pbrt_path(const std::string& path);

// `file_prefix` is prepended to the files the scene names (meshes, images), which are
// relative to the pbrt file's folder: empty when the YAML is read from that folder, the
// way from the YAML's folder to it for `snell convert`. Throws SceneError.
PbrtSceneText pbrt_scene(const std::string& path, const std::string& file_prefix = "");

}  // namespace snell
