#!/usr/bin/env bash
# Installs, from Debian 12's packages, whatever TaskMatrix needs that this machine lacks.
# Run as root (or with sudo available). Does nothing when everything is already installed.
set -euo pipefail

packages=(
  g++ cmake make ccache pkg-config ninja-build
  clang-format python3                # scripts/check.sh: the format and the generated robot files
  libeigen3-dev                       # core
  libsimbody-dev                      # dynamics adapter
  libfcl-dev libassimp-dev libqhull-dev  # collision adapter (meshes: assimp reads them, qhull makes hulls)
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev  # planning adapter
  libmuparser-dev                     # macro-task guards (execution manager)
  libcli11-dev                        # the taskmatrix command-line program
  graphviz                            # drawing macro tasks (dot -Tsvg)
  libpugixml-dev liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev  # XML and URDF input
  libelf-dev                          # plugin libraries: their ELF symbols read before dlopen
  catch2                              # tests
  libbenchmark-dev liborocos-kdl-dev libboost-dev  # benchmarks (peers: KDL, Boost.MSM, Boost.Statechart)
  clang-14 libclang-rt-14-dev llvm-14  # fuzzing: libFuzzer, the sanitizer runtimes, llvm-symbolizer (scripts/fuzz.sh, docs/fuzzing.md)
  chromium python3                    # the replay page's test: headless Chromium, and a PNG check (docs/pictures.md)
  python3-dev pybind11-dev python3-numpy python3-pytest  # the taskmatrix Python module and its tests (docs/python.md)
)
# npm fetches three.js for the replay pages at build time. Machines of this kind have Node.js and
# npm already (not from Debian: then Debian's npm would conflict); elsewhere Debian's npm does.
if ! command -v npm >/dev/null; then packages+=(npm); fi

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
