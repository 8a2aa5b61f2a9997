# Build-time generators. They run on the build machine while the library builds, so
# they are compiled optimized and without the sanitizers or fuzzing instrumentation of
# the rest of the tree (a sanitized generator would only be slower, not safer: its
# output is checked by the library's tests).
set_property(DIRECTORY PROPERTY COMPILE_OPTIONS -O2 -Wall -Wextra)
set_property(DIRECTORY PROPERTY LINK_OPTIONS "")

add_executable(rgb2spec_gen rgb2spec_gen.cpp
  ${CMAKE_SOURCE_DIR}/src/snell/spectrum/sigmoid_fit.cpp
  ${CMAKE_SOURCE_DIR}/src/snell/spectrum/color_space.cpp
  ${CMAKE_SOURCE_DIR}/src/snell/spectrum/spectrum.cpp
  ${CMAKE_SOURCE_DIR}/src/snell/spectrum/cie.cpp
  ${CMAKE_BINARY_DIR}/generated/cie_data.cpp)
target_include_directories(rgb2spec_gen PRIVATE ${CMAKE_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
target_link_libraries(rgb2spec_gen PRIVATE Threads::Threads)

set(SNELL_RGB2SPEC_BIN ${CMAKE_BINARY_DIR}/generated/rgb2spec_srgb.bin PARENT_SCOPE)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/generated/rgb2spec_srgb.bin
  COMMAND rgb2spec_gen ${CMAKE_BINARY_DIR}/generated/rgb2spec_srgb.bin
  DEPENDS rgb2spec_gen
  COMMENT "Fitting the RGB-to-spectrum table")
add_custom_target(snell_rgb2spec DEPENDS ${CMAKE_BINARY_DIR}/generated/rgb2spec_srgb.bin)
