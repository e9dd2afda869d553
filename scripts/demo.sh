#!/usr/bin/env bash
# Installs what is missing, builds the main demos and runs them (see README.md): the humanoid in
# the kinematic simulator doing the paper's pick-and-place (within reach, out of reach, starting
# with a pen in its hand, and with a cup too large for its hand, which runs the recovery path) and
# facing-and-waving. Each prints its
# execution trace and checks, and writes a timeline picture and a drawing of its macro task into
# demo-output/ (or $DEMO_OUTPUT). Add --dynamic to run them in the Simbody dynamic simulator.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${BUILD_DIR:-build-demo}  # Release, apart from the test build (scripts/test.sh: build/, -O1)
out=${DEMO_OUTPUT:-demo-output}
mkdir -p "$out"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTASKMATRIX_BUILD_TESTS=OFF
cmake --build "$build" --target pick_and_place facing_and_waving -j "$(nproc)"
status=0
for scenario in near far holding too-large; do
  echo "=== pick-and-place: $scenario ==="
  "$build"/examples/pick_and_place "$out" "$scenario" "$@" || status=1
done
echo "=== facing-and-waving ==="
"$build"/examples/facing_and_waving "$out" "$@" || status=1
echo "pictures in $out/"
exit $status
