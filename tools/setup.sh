#!/usr/bin/env bash
# Install what is missing (Debian packages) and build mhf into build/.
# Used by tools/quickstart.sh, tools/check.sh and .ci/run. python3-dev,
# python3-numpy and python3-pytest: the Python module and its tests (docs/python.md).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

pkgs=(build-essential cmake pkg-config libfftw3-dev libopenblas-dev
      libfyaml-dev libplplot-dev plplot-driver-cairo python3 clang-format
      libopenmpi-dev openmpi-bin   # OpenMPI: mpirun mhf suite (optional: -DMHF_MPI=OFF)
      python3-dev python3-numpy python3-pytest) # the Python module (optional: -DMHF_PYTHON=OFF)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

build="${MHF_BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo ${MHF_CMAKE_FLAGS:-} >/dev/null
cmake --build "$build" -j "$(nproc)" 2>&1 | grep -Ev '^\[|^make|Entering|Leaving|Consolidate' || true
test -x "$build/mhf" || { echo "setup: the build failed" >&2; exit 1; }
