#!/usr/bin/env bash
# Fresh machine to the whole test suite: install, build, run ctest.
# Tests that need ../shared/data/records skip (and say so) when it is absent.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash tools/setup.sh
cd "${MHF_BUILD_DIR:-build}"
ctest --output-on-failure -j "$(nproc)" "$@"
