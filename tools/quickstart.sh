#!/usr/bin/env bash
# Fresh machine to first result: install, build, run the default case
# (the six-storey frame, Case III, under mhf's own synthetic ground motion).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash tools/setup.sh
./build/mhf run cases/frame6/demo.yaml -o out/demo "$@"
