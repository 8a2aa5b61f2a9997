// libFuzzer's entry point for one target, chosen when the executable is built
// (SNELL_FUZZ_TARGET): fuzz-scene, fuzz-ply, fuzz-obj, fuzz-bpt, fuzz-image.
#include <cstdio>
#include <cstdlib>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const snell::fuzz::Target* target = [] {
        const auto* t = snell::fuzz::find_target(SNELL_FUZZ_TARGET);
        if (!t) {
            std::fprintf(stderr, "no fuzzing target '%s'\n", SNELL_FUZZ_TARGET);
            std::abort();
        }
        return t;
    }();
    target->run(data, size);
    return 0;
}
