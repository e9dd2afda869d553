#!/usr/bin/env bash
# Installs what is missing, builds the main demos and runs them (see README.md): the humanoid in
# the kinematic simulator doing the paper's pick-and-place (within reach, out of reach, starting
# with a pen in its hand, and with a cup too large for its hand, which runs the recovery path) and
# facing-and-waving. Each prints its
# execution trace and checks, and writes a timeline picture and a drawing of its macro task into
# demo-output/ (or $DEMO_OUTPUT). Add --dynamic to run them in the Simbody dynamic simulator.
#
# --robot g1 runs them on the Unitree G1 as published (../shared/robots/unitree_g1: its URDF and
# STL meshes, never copied here; the chain map, postures, motions and exclusions are the project's,
# in tests/data): facing-and-waving, planned and checked against its meshes, and pick-and-place,
# its Dex3 hand grasping the cup (the chain map's <hand>), the table raised to where its arm takes it.
set -euo pipefail
cd "$(dirname "$0")/.."
robot=""
args=()
while (($#)); do
  case "$1" in
    --robot) robot=${2:?--robot needs a name (g1)}; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
if [[ -n $robot && $robot != g1 ]]; then
  echo "demo.sh: --robot $robot: the robots it knows are g1 (the built-in ones need no option)" >&2
  exit 2
fi
bash scripts/install-deps.sh
build=${BUILD_DIR:-build-demo}  # Release, apart from the test build (scripts/test.sh: build/, -O1)
out=${DEMO_OUTPUT:-demo-output}
mkdir -p "$out"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTASKMATRIX_BUILD_TESTS=OFF
cmake --build "$build" --target pick_and_place facing_and_waving -j "$(nproc)"
status=0
if [[ $robot == g1 ]]; then
  g1=${TASKMATRIX_SHARED_ROBOTS_DIR:-../shared/robots}/unitree_g1
  if [[ ! -f $g1/g1_29dof_with_hand_rev_1_0.urdf ]]; then
    echo "demo.sh: the G1 is not at $g1 (it lives in the shared folder beside the project)" >&2
    exit 1
  fi
  echo "=== facing-and-waving on the Unitree G1 ==="
  "$build"/examples/facing_and_waving "$out" g1 --urdf "$g1/g1_29dof_with_hand_rev_1_0.urdf" \
    --chains tests/data/unitree_g1.chains.xml --robot-dir tests/data/unitree_g1 \
    --exclusions tests/data/unitree_g1.exclusions.xml ${args[@]+"${args[@]}"} || status=1
  echo "=== pick-and-place on the Unitree G1 ==="
  "$build"/examples/pick_and_place "$out" g1 --urdf "$g1/g1_29dof_with_hand_rev_1_0.urdf" \
    --chains tests/data/unitree_g1.chains.xml --robot-dir tests/data/unitree_g1 \
    --exclusions tests/data/unitree_g1.exclusions.xml ${args[@]+"${args[@]}"} || status=1
  echo "pictures in $out/"
  exit $status
fi
for scenario in near far holding too-large; do
  echo "=== pick-and-place: $scenario ==="
  "$build"/examples/pick_and_place "$out" "$scenario" ${args[@]+"${args[@]}"} || status=1
done
echo "=== facing-and-waving ==="
"$build"/examples/facing_and_waving "$out" ${args[@]+"${args[@]}"} || status=1
echo "pictures in $out/"
exit $status
