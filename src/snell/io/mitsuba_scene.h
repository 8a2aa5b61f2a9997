// A Mitsuba 3 scene file (`snell render scene.xml`): its XML (pugixml) read as Mitsuba 3
// defines it (`<default>` and `$name` substitution, `<include>`, `<ref>`, `id`s,
// `<transform>` with translate/rotate/scale/matrix/lookat) and translated into snell
// YAML, which the YAML front end then builds, as glTF and pbrt files are. What snell
// renders differently, or not at all, is named in a warning; what it cannot read is a
// `file:line:column` error of the XML file.
//
// Mitsuba's camera is right-handed as snell's is (looking along +z with +y up, +x is on
// the left), so scenes keep their coordinates; a camera whose to_world mirrors is
// matched by mirroring the scene.
#pragma once

#include <string>
#include <vector>

#include "snell/io/yaml_writer.h"

namespace snell {

struct MitsubaSceneText {
    std::string yaml;
    std::vector<std::string> warnings;  // "file:line:column: warning: ..."
    yaml_writer::SourceMap sources;     // the element each part of `yaml` came from
};

bool is_mitsuba_path(const std::string& path);

// `file_prefix` is prepended to the files the scene names (meshes, images), which are
// relative to the XML file's folder; see pbrt_scene(). Throws SceneError.
MitsubaSceneText mitsuba_scene(const std::string& path,
                               const std::string& file_prefix = "");

}  // namespace snell
