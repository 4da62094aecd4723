#!/usr/bin/env bash
# Set up, build and test aqmesh:  bash .ci/test.sh [--build-only]
#   1. as root, apt-get install the Debian packages that are missing
#   2. configure a fresh build folder ($AQ_BUILD_DIR, default ./build)
#      with warnings as errors and VTK, TetGen and GDAL required
#   3. build with 2 jobs, then run the whole test suite (unless --build-only)
set -euo pipefail

cd "$(dirname "$0")/.."
build="${AQ_BUILD_DIR:-build}"
packages=(cmake g++ make libvtk9-dev libtet1.5-dev libgdal-dev python3 python3-vtk9 gmsh python3-gmsh libgfortran5
  python3-gdal # the GIS import test and examples/gis/make_gis_example.py
  xvfb xauth # an X server for VTK's off-screen rendering of mesh3d.png (tests/cli/pictures.cmake)
  clang libclang-rt-14-dev) # clang: the sanitizer and fuzzer builds (.ci/sanitize.sh, .ci/fuzz.sh)

echo "== aqmesh: checking Debian packages"
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "   all present"
elif [ "$(id -u)" -ne 0 ]; then
  echo "   missing: ${missing[*]} (not root: install them yourself)"
else
  echo "   installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi

echo "== aqmesh: configuring a fresh $build"
rm -rf -- "${build:?}"
cmake -S . -B "$build" -DAQ_WERROR=ON -DCMAKE_BUILD_TYPE=Release \
  -DAQ_WITH_VTK=ON -DAQ_WITH_TETGEN=ON -DAQ_WITH_GDAL=ON

echo "== aqmesh: building"
cmake --build "$build" -j2

if [ "${1:-}" = "--build-only" ]; then
  exit 0
fi
echo "== aqmesh: running the tests"
cd "$build"
ctest --output-on-failure -j2
echo "== aqmesh: all tests passed"
