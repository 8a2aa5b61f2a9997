// Which instruction sets the accelerators may use beyond the build's baseline (x86-64:
// SSE2). Code for AVX2 is compiled alongside the baseline code and chosen at run time,
// so one binary runs on every x86-64 CPU. The environment variable SNELL_ISA=baseline
// (read once) or use_baseline_isa(true) (for tests) keeps to the baseline.
#pragma once

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace snell {

namespace detail {
inline std::atomic<int>& baseline_override() {
    static std::atomic<int> v{-1};  // -1: not set by a call
    return v;
}
}  // namespace detail

// For tests: builds after this call use (true) or stop forcing (false) the baseline.
inline void use_baseline_isa(bool on) { detail::baseline_override() = on ? 1 : 0; }

// Whether accelerators built now may use AVX2.
inline bool cpu_has_avx2() {
#if defined(__x86_64__) && defined(__GNUC__)
    int o = detail::baseline_override();
    if (o == 1) return false;
    if (o == -1) {
        static const bool env_baseline = [] {
            const char* e = std::getenv("SNELL_ISA");
            return e && std::strcmp(e, "baseline") == 0;
        }();
        if (env_baseline) return false;
    }
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

}  // namespace snell
