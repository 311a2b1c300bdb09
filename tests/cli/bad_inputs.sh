#!/usr/bin/env bash
# The catalogue of malformed inputs in tests/bad/ (docs/robustness.md): each
# must exit 2 with one line on stderr, "mhf: FILE:LINE:COL: message", the
# message matching the entry's regular expression, and leave nothing in the
# output folder.
#
# An entry is NAME.yaml (a case) or NAME.gen (a bash script that writes the
# case to the path given as $1, for inputs too large to keep in the tree).
# Directives in its first lines:
#   # expect: REGEX      (required; or a file NAME.expect holding REGEX)
#   # method: M          run with --method M (default linear)
#   # limit-mb: MB       cap the address space at MB megabytes (ulimit -v), to
#                        show the input is refused before anything large is
#                        allocated (not under the sanitizers, which reserve
#                        terabytes of shadow memory)
# Record files for the entries are in tests/bad/records/.
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH/gen"
asan=0
grep -q -a __asan_init "$MHF" && asan=1
pass=0; fail=0

directive() { # FILE NAME -> value of "# NAME: value" in the first 5 lines
  head -n 5 "$1" | sed -n "s/^# $2: //p" | head -n 1
}

for f in "$SRC"/tests/bad/*.yaml "$SRC"/tests/bad/*.gen; do
  [ -e "$f" ] || continue
  base=$(basename "$f"); name=${base%.*}
  if [ -f "$SRC/tests/bad/$name.expect" ]; then
    want=$(cat "$SRC/tests/bad/$name.expect")
  else
    want=$(directive "$f" expect)
  fi
  if [ -z "$want" ]; then echo "FAIL: $name: no '# expect:' line"; fail=$((fail+1)); continue; fi
  method=$(directive "$f" method); method=${method:-linear}
  limit=$(directive "$f" limit-mb)
  case_file=$f
  if [ "${base##*.}" = gen ]; then
    case_file="$SCRATCH/gen/$name.yaml"
    bash "$f" "$case_file" || { echo "FAIL: $name: the generator failed"; fail=$((fail+1)); continue; }
  fi
  out="$SCRATCH/out_$name"
  (
    [ -n "$limit" ] && [ $asan -eq 0 ] && ulimit -v $((limit * 1024))
    exec "$MHF" run "$case_file" --method "$method" -o "$out"
  ) >"$SCRATCH/stdout" 2>"$SCRATCH/stderr"
  rc=$?
  err=$(cat "$SCRATCH/stderr")
  lines=$(wc -l <"$SCRATCH/stderr")
  ok=1
  [ "$rc" -eq 2 ] || { echo "FAIL: $name: exit $rc, want 2"; ok=0; }
  [ "$lines" -eq 1 ] || { echo "FAIL: $name: $lines lines on stderr, want 1"; ok=0; }
  echo "$err" | grep -Eq "^mhf: [^:]+:[0-9]+:[0-9]+: " || { echo "FAIL: $name: no FILE:LINE:COL in: $err"; ok=0; }
  echo "$err" | grep -Eq -- "$want" || { echo "FAIL: $name: message does not match /$want/: $err"; ok=0; }
  if [ -d "$out" ] && [ -n "$(ls -A "$out")" ]; then echo "FAIL: $name: left files in $out"; ok=0; fi
  rm -f "$SCRATCH/gen/$name.yaml"
  if [ $ok -eq 1 ]; then echo "PASS: $name: $err"; pass=$((pass+1)); else fail=$((fail+1)); fi
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
