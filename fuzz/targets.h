// The fuzzing targets: each takes one input as bytes and feeds it to a parser (and, for
// scenes, the renderer) the way a user's file would reach it. Errors the input deserves
// (InputError, SceneError, MeshError, ImageError) are the expected outcome and are
// swallowed; anything else (a crash, a sanitizer report, another exception, a hang) is
// a finding. libFuzzer drives them (fuzz/fuzz_main.cpp); the test suite runs every
// committed seed and regression input through them too (tests/fuzz_inputs_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace snell::fuzz {

struct Target {
    const char* name;
    void (*run)(const uint8_t* data, size_t size);
};

// scene, ply, obj, bpt, image, checkpoint, gltf, pbrt, mitsuba, serialized, bsdf, vdb.
const std::vector<Target>& targets();
const Target* find_target(const std::string& name);

}  // namespace snell::fuzz
