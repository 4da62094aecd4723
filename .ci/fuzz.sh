#!/usr/bin/env bash
# Build the libFuzzer targets of fuzz/ (clang, -DAQ_FUZZ=ON, $AQ_FUZZ_DIR,
# default ./build-fuzz) and run each from the committed seed corpus for a
# fixed number of inputs from a fixed seed ($AQ_FUZZ_SEED, default 1;
# about a minute each here), at most $AQ_FUZZ_SECONDS (default 120): the
# same inputs on every run, so a CI verdict can be reproduced.  Explore
# with other seeds by hand (AQ_FUZZ_SEED=0: a random one).  A crash, leak, UBSan report, timeout or
# AQ_ERR_INTERNAL fails the script; the reproducer is left in
# $AQ_FUZZ_DIR/artifacts/ (make it a regression test: fuzz/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${AQ_FUZZ_DIR:-build-fuzz}"
seconds="${AQ_FUZZ_SECONDS:-120}"
seed="${AQ_FUZZ_SEED:-1}"
echo "== aqmesh: configuring a fresh $build (clang, libFuzzer)"
rm -rf -- "${build:?}"
CC=clang CXX=clang++ cmake -S . -B "$build" -DAQ_WERROR=ON -DCMAKE_BUILD_TYPE=Release \
  -DAQ_FUZZ=ON -DAQ_WITH_VTK=OFF -DAQ_WITH_TETGEN=OFF -DAQ_WITH_GDAL=OFF -DBUILD_TESTING=OFF
cmake --build "$build" -j2 --target fuzz_model fuzz_pipeline2d
mkdir -p "$build/artifacts"
for t in model pipeline2d; do
  runs=2000000                           # the reader: about 40,000 inputs/s
  [ $t = pipeline2d ] && runs=15000      # whole 2D meshings: about 250 inputs/s
  echo "== aqmesh: fuzzing fuzz_$t: $runs inputs from seed $seed (at most $seconds s)"
  work="$build/corpus_$t" # new inputs go here, the committed corpus stays as it is
  mkdir -p "$work"
  "$build/fuzz/fuzz_$t" -seed="$seed" -runs="$runs" -max_total_time="$seconds" -max_len=8192 -timeout=20 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" \
    "$work" "fuzz/corpus/$t" 2>&1 | grep -v '^#[0-9]' || { echo "fuzz_$t failed: see $build/artifacts/"; exit 1; }
done
echo "== aqmesh: fuzzers found nothing"
