#!/usr/bin/env bash
# valgrind memcheck on the main job (README: mhf run cases/frame6/demo.yaml):
# no invalid read or write, no use of uninitialised values, no definite or
# indirect leak (docs/robustness.md). Skips (77) when valgrind is not
# installed, and in a sanitizer build (valgrind cannot run ASan binaries;
# ASan checks the same things there).
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
if ! command -v valgrind >/dev/null 2>&1; then
  echo "SKIP: valgrind is not installed"
  exit 77
fi
if grep -q -a __asan_init "$MHF"; then
  echo "SKIP: $MHF is built with AddressSanitizer"
  exit 77
fi
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
  --track-origins=yes --log-file="$SCRATCH/valgrind.log" \
  "$MHF" run "$SRC/cases/frame6/demo.yaml" -o "$SCRATCH/demo" >"$SCRATCH/stdout" 2>"$SCRATCH/stderr"
rc=$?
summary=$(grep -E "ERROR SUMMARY|definitely lost|indirectly lost" "$SCRATCH/valgrind.log" | sed 's/^==[0-9]*== //')
if [ $rc -eq 0 ] && [ -s "$SCRATCH/demo/summary.json" ]; then
  echo "PASS: valgrind memcheck is clean on mhf run cases/frame6/demo.yaml"
  echo "$summary"
  exit 0
fi
echo "FAIL: valgrind exit $rc"
cat "$SCRATCH/valgrind.log" "$SCRATCH/stderr"
exit 1
