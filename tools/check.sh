#!/usr/bin/env bash
# Fresh machine to the whole test suite, in five builds (docs/robustness.md):
#   1. build/       the normal build (tools/setup.sh installs what is missing); ctest;
#                   then the format check (tools/format.sh)
#   1b. build-shared/ the same suite with BUILD_SHARED_LIBS=ON: the tests of the
#                   public API and the example link libmhf.so
#   2. build-asan/  the same suite under AddressSanitizer and UndefinedBehaviorSanitizer
#                   (-DMHF_SANITIZE=ON); ctest
#   3. build-tsan/  ThreadSanitizer (-DMHF_SANITIZE=thread): only the test of plans shared
#                   by threads (unit.test_concurrent_plans), built and run
#   4. build-fuzz/  when clang is installed: the libFuzzer targets, each run for
#                   MHF_FUZZ_SECONDS seconds (default 10) on its corpus (ctest -R fuzz)
# Tests that need ../shared/data/records skip (and say so) when it is absent.
# MHF_CHECK_QUICK=1 runs only the first build. The folders can be moved with
# MHF_BUILD_DIR, MHF_SHARED_BUILD_DIR, MHF_ASAN_BUILD_DIR, MHF_TSAN_BUILD_DIR,
# MHF_FUZZ_BUILD_DIR. Extra arguments go to
# the ctest of the first two builds (e.g. -R bad_inputs).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
jobs=$(nproc)
t0=$(date +%s)
stage() { echo "== check: $* (at $(($(date +%s) - t0)) s)"; }

stage "normal build and tests"
bash tools/setup.sh
(cd "${MHF_BUILD_DIR:-build}" && ctest --output-on-failure -j "$jobs" "$@")

stage "format (clang-format --dry-run -Werror)"
bash tools/format.sh

if [ "${MHF_CHECK_QUICK:-0}" != 1 ]; then
  stage "shared-library build (BUILD_SHARED_LIBS=ON) and tests"
  shared="${MHF_SHARED_BUILD_DIR:-build-shared}"
  MHF_BUILD_DIR="$shared" MHF_CMAKE_FLAGS="-DBUILD_SHARED_LIBS=ON" bash tools/setup.sh
  (cd "$shared" && ctest --output-on-failure -j "$jobs" "$@")

  stage "sanitizer build (ASan + UBSan) and tests"
  asan="${MHF_ASAN_BUILD_DIR:-build-asan}"
  MHF_BUILD_DIR="$asan" MHF_CMAKE_FLAGS="-DMHF_SANITIZE=ON" bash tools/setup.sh
  (cd "$asan" && ctest --output-on-failure -j "$jobs" "$@")

  stage "ThreadSanitizer build: plans shared by threads"
  tsan="${MHF_TSAN_BUILD_DIR:-build-tsan}"
  cmake -S . -B "$tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMHF_SANITIZE=thread \
    -DMHF_BUILD_TESTS=ON >/dev/null
  cmake --build "$tsan" -j "$jobs" --target test_concurrent_plans 2>&1 |
    grep -Ev '^\[|^make|Entering|Leaving|Consolidate' || true
  TSAN_OPTIONS="halt_on_error=1 exitcode=66" "$tsan/tests/test_concurrent_plans"

  if command -v clang >/dev/null 2>&1; then
    stage "fuzz targets (clang, libFuzzer, ${MHF_FUZZ_SECONDS:-10} s each)"
    fuzz="${MHF_FUZZ_BUILD_DIR:-build-fuzz}"
    CC=clang cmake -S . -B "$fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMHF_SANITIZE=ON \
      -DMHF_FUZZ=ON -DMHF_BUILD_TESTS=OFF -DMHF_FUZZ_SECONDS="${MHF_FUZZ_SECONDS:-10}" >/dev/null
    targets=(fuzz_case fuzz_run fuzz_record_auto fuzz_record_at2 fuzz_record_single
             fuzz_record_two_column fuzz_record_csv fuzz_spectrum fuzz_matrix_market
             fuzz_suite fuzz_compare fuzz_psd)
    cmake --build "$fuzz" -j "$jobs" --target "${targets[@]}" 2>&1 |
      grep -Ev '^\[|^make|Entering|Leaving|Consolidate' || true
    (cd "$fuzz" && ctest --output-on-failure -j "$jobs" -R '^fuzz\.')
  else
    stage "clang is not installed: the fuzz targets are skipped"
  fi
fi
stage "all passed"
