# libFuzzer harnesses (clang only): cmake -S . -B build-fuzz -DSNELL_FUZZ=ON
#   -DCMAKE_CXX_COMPILER=clang++; fuzz/run.sh builds and runs them.
foreach(target scene ply obj bpt image checkpoint gltf pbrt mitsuba serialized bsdf vdb vol)
  add_executable(fuzz-${target} fuzz_main.cpp targets.cpp)
  target_compile_definitions(fuzz-${target} PRIVATE SNELL_FUZZ_TARGET="${target}"
                             SNELL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(fuzz-${target} PRIVATE snell_lib)
  target_link_options(fuzz-${target} PRIVATE -fsanitize=fuzzer)
endforeach()
