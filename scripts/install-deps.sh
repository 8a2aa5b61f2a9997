#!/usr/bin/env bash
# Installs snell's build and test dependencies from Debian 12's packages (run as root,
# or it uses sudo). Embree is optional: only the ray-casting benchmark links it.
set -euo pipefail
packages=(
  build-essential cmake pkg-config clang-format
  libyaml-cpp-dev        # scene files, with line/column marks
  libtinyobjloader-dev   # OBJ meshes and their MTL materials
  libtinygltf-dev        # glTF 2.0 meshes, materials, cameras and lights
  nlohmann-json3-dev     #   tinygltf's JSON parser
  libpugixml-dev         # Mitsuba 3 scenes (XML)
  zlib1g-dev             # gzipped PLY meshes (.ply.gz) and Mitsuba .serialized meshes
  libstb-dev             # Radiance HDR reading, PNG writing
  libpng-dev             # PNG reading
  libjpeg-dev            # JPEG reading (libjpeg-turbo)
  libopenexr-dev         # EXR output and input
  libtbb-dev             # oneTBB: tiles on every core
  libcli11-dev           # command-line parsing
  libgtest-dev           # tests
  libbenchmark-dev       # bench/
  libembree-dev          # bench/: Embree 3 as the ray-casting yardstick
  povray                 # bench/povray.sh: POV-Ray 3.7 as the Whitted-scene yardstick
  python3                # bench/: scene generators
  clang                  # the sanitized test build and fuzz/'s libFuzzer harnesses
  pybind11-dev           # the Python module (optional: built when found)
  python3-dev            #   with the system Python's headers,
  python3-numpy          #   NumPy arrays for images,
  python3-pytest         #   and its tests
  libopenvdb-dev         # OpenVDB density grids for media (optional: built when found)
  libboost-dev           #   whose headers OpenVDB's include (Debian omits the dependency)
  libopenmpi-dev         # distributed rendering over MPI (optional: built when found)
  openmpi-bin            # mpirun, for the distributed tests
  colord-data            # CIE colour-matching functions and illuminants (spectral rendering)
)
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
