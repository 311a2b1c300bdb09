#!/usr/bin/env bash
# The catalogue of malformed cases in tests/bad/: each must exit 2 with one
# line on stderr, "mhf: FILE:LINE:COL: message", the message matching the
# case's "# expect: REGEX" first line (or NAME.expect), and leave nothing in
# the output folder.
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
pass=0; fail=0
for f in "$SRC"/tests/bad/*.yaml; do
  name=$(basename "$f" .yaml)
  if [ -f "$SRC/tests/bad/$name.expect" ]; then
    want=$(cat "$SRC/tests/bad/$name.expect")
  else
    want=$(head -n 1 "$f" | sed -n 's/^# expect: //p')
  fi
  out="$SCRATCH/out_$name"
  "$MHF" run "$f" --method linear -o "$out" >"$SCRATCH/stdout" 2>"$SCRATCH/stderr"
  rc=$?
  err=$(cat "$SCRATCH/stderr")
  lines=$(wc -l <"$SCRATCH/stderr")
  ok=1
  [ "$rc" -eq 2 ] || { echo "FAIL: $name: exit $rc, want 2"; ok=0; }
  [ "$lines" -eq 1 ] || { echo "FAIL: $name: $lines lines on stderr, want 1"; ok=0; }
  echo "$err" | grep -Eq "^mhf: [^:]+:[0-9]+:[0-9]+: " || { echo "FAIL: $name: no FILE:LINE:COL in: $err"; ok=0; }
  echo "$err" | grep -Eq -- "$want" || { echo "FAIL: $name: message does not match /$want/: $err"; ok=0; }
  if [ -d "$out" ] && [ -n "$(ls -A "$out")" ]; then echo "FAIL: $name: left files in $out"; ok=0; fi
  if [ $ok -eq 1 ]; then echo "PASS: $name: $err"; pass=$((pass+1)); else fail=$((fail+1)); fi
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
