#!/usr/bin/env bash
# Set up and build aqmesh (as .ci/test.sh does), then mesh the bundled
# example into ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/test.sh --build-only
echo "== aqmesh: meshing the bundled example into out/"
"./${AQ_BUILD_DIR:-build}/aqmesh" -o out
echo "== aqmesh: done, see out/"
