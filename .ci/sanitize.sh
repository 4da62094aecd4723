#!/usr/bin/env bash
# The quick tests under AddressSanitizer + UndefinedBehaviorSanitizer:
# clang, -DAQ_SANITIZE=ON, a separate build folder ($AQ_ASAN_DIR, default
# ./build-asan).  Run after .ci/test.sh (which installs clang).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${AQ_ASAN_DIR:-build-asan}"
echo "== aqmesh: configuring a fresh $build (clang, ASan+UBSan)"
rm -rf -- "${build:?}"
CC=clang CXX=clang++ cmake -S . -B "$build" -DAQ_WERROR=ON -DCMAKE_BUILD_TYPE=Release \
  -DAQ_SANITIZE=ON -DAQ_WITH_VTK=ON -DAQ_WITH_TETGEN=ON -DAQ_WITH_GDAL=ON
echo "== aqmesh: building with sanitizers"
cmake --build "$build" -j2
echo "== aqmesh: running the quick tests under the sanitizers"
# halt on the first report; leaks count (VTK's and GDAL's own at exit are
# not instrumented, so they are not seen)
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1
export LSAN_OPTIONS="suppressions=$PWD/.ci/lsan.supp"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$build"
# (cli_install_consumer builds an outside program with the default compiler
# and no sanitizer runtime against the installed, instrumented libraries:
# it tests the package, which the normal build already does)
ctest --output-on-failure -j2 -L quick -E '^cli_install_consumer$'
echo "== aqmesh: quick tests clean under ASan+UBSan"
