cmake_minimum_required(VERSION 3.25)
project(snell VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SNELL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SNELL_TSAN "Build with ThreadSanitizer" OFF)
option(SNELL_MPI "Distributed rendering over MPI, when CMake finds it (Open MPI)" ON)
option(SNELL_BENCH "Build the benchmarks in bench/" ON)
option(SNELL_WERROR "Treat warnings as errors" OFF)
option(SNELL_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang), with ASan and UBSan" OFF)
option(SNELL_PYTHON "The Python module (pybind11, NumPy), when CMake finds them" ON)

add_compile_options(-Wall -Wextra)
# No fused multiply-adds anywhere: code compiled for an instruction set with FMA (a
# target attribute, another architecture's baseline) then computes exactly the baseline
# x86-64 figures, so an image does not depend on the machine's instruction set. On
# x86-64 today's code has none to contract, so this changes no result.
add_compile_options(-ffp-contract=off)
if(SNELL_WERROR)
  add_compile_options(-Werror)
endif()
if(SNELL_FUZZ)
  # Coverage for libFuzzer in every object; the harnesses link the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SNELL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SNELL_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(yaml-cpp REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(pugixml REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(GTest REQUIRED)
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
# OpenVDB (optional): density grids from .vdb files. Found by hand: its CMake modules
# would replace the TBB and OpenEXR ones above.
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
find_library(OPENVDB_LIBRARY openvdb)
if(SNELL_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# The demo scene, compiled in from scenes/whitted.yaml (one source of truth).
file(READ ${CMAKE_SOURCE_DIR}/scenes/whitted.yaml SNELL_DEMO_SCENE)
configure_file(src/snell/io/demo_scene.cpp.in ${CMAKE_BINARY_DIR}/generated/demo_scene.cpp @ONLY)
configure_file(src/snell/version.h.in ${CMAKE_BINARY_DIR}/generated/snell/version.h @ONLY)
# The CIE tables (generated/cie_data.cpp) and the RGB-to-spectrum table that a
# generator in tools/ fits at build time.
include(cmake/CieData.cmake)
add_subdirectory(tools)

file(GLOB SNELL_SOURCES CONFIGURE_DEPENDS src/snell/*/*.cpp)
list(FILTER SNELL_SOURCES EXCLUDE REGEX "_test\\.cpp$")
if(NOT MPI_CXX_FOUND)
  list(FILTER SNELL_SOURCES EXCLUDE REGEX "render/distributed\\.cpp$")
endif()
add_library(snell_lib STATIC ${SNELL_SOURCES} ${CMAKE_BINARY_DIR}/generated/demo_scene.cpp
            ${CMAKE_BINARY_DIR}/generated/cie_data.cpp)
add_dependencies(snell_lib snell_rgb2spec)
set_source_files_properties(src/snell/spectrum/rgb_to_spectrum.cpp PROPERTIES
  OBJECT_DEPENDS ${SNELL_RGB2SPEC_BIN}
  COMPILE_DEFINITIONS SNELL_RGB2SPEC_BIN="${SNELL_RGB2SPEC_BIN}")
set_target_properties(snell_lib PROPERTIES OUTPUT_NAME snell)
target_include_directories(snell_lib PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_include_directories(snell_lib SYSTEM PRIVATE ${STB_INCLUDE_DIR})
if(SNELL_SANITIZE OR SNELL_FUZZ)
  # Third-party stb: see the file's comment for the one check it is spared.
  set_source_files_properties(src/snell/image/stb_impl.cpp PROPERTIES
                              COMPILE_OPTIONS -fno-sanitize=nonnull-attribute)
  # OpenVDB's trees hold TBB concurrent_hash_maps, whose iterators (TBB's headers,
  # compiled here) static_cast the small-integer sentinels TBB keeps in bucket
  # pointers; clang's alignment check reports those casts when a tree is destroyed.
  set_source_files_properties(src/snell/io/vdb_reader.cpp PROPERTIES
                              COMPILE_OPTIONS -fno-sanitize=alignment)
endif()
target_link_libraries(snell_lib PUBLIC yaml-cpp TBB::tbb
                      PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF pugixml::pugixml OpenEXR::OpenEXR PNG::PNG
                              JPEG::JPEG ZLIB::ZLIB)
if(OPENVDB_INCLUDE_DIR AND OPENVDB_LIBRARY)
  target_include_directories(snell_lib SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR})
  target_link_libraries(snell_lib PRIVATE ${OPENVDB_LIBRARY})
  target_compile_definitions(snell_lib PUBLIC SNELL_HAVE_OPENVDB=1)
  message(STATUS "snell: OpenVDB density grids (${OPENVDB_LIBRARY})")
else()
  message(STATUS "snell: no OpenVDB found: .vdb media are not read")
endif()
if(MPI_CXX_FOUND)
  target_link_libraries(snell_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(snell_lib PUBLIC SNELL_HAVE_MPI=1)
  message(STATUS "snell: distributed rendering with MPI ${MPI_CXX_VERSION}")
else()
  message(STATUS "snell: no MPI found: distributed rendering is not built")
endif()

add_executable(snell src/cli/main.cpp)
target_link_libraries(snell PRIVATE snell_lib CLI11::CLI11)

# Tests live beside the code (src/snell/*/*_test.cpp) and in tests/; one binary.
enable_testing()
file(GLOB SNELL_TESTS CONFIGURE_DEPENDS src/snell/*/*_test.cpp tests/*_test.cpp)
add_executable(snell_tests ${SNELL_TESTS} tests/test_util.cpp fuzz/targets.cpp)
target_include_directories(snell_tests PRIVATE tests fuzz)
target_link_libraries(snell_tests PRIVATE snell_lib GTest::gtest GTest::gtest_main JPEG::JPEG
                      ZLIB::ZLIB)
target_compile_definitions(snell_tests PRIVATE
  SNELL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SNELL_BINARY="$<TARGET_FILE:snell>")
add_dependencies(snell_tests snell)
include(GoogleTest)
gtest_discover_tests(snell_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(SNELL_BENCH)
  add_subdirectory(bench)
  target_compile_definitions(snell_tests PRIVATE SNELL_BENCH_BINARY="$<TARGET_FILE:snell-bench>")
  add_dependencies(snell_tests snell-bench)
endif()

if(SNELL_FUZZ)
  add_subdirectory(fuzz)
endif()

if(SNELL_PYTHON AND NOT SNELL_SANITIZE AND NOT SNELL_TSAN AND NOT SNELL_FUZZ)
  # The module links the library into a shared object.
  set_target_properties(snell_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()
