#!/usr/bin/env bash
# `mhf suite --resume` (docs/suites.md): killed with SIGKILL at random moments
# (a few times), then resumed, the suite's suite.csv and suite.json are
# byte-identical to an uninterrupted run; a resumed run reuses the finished
# runs (an unchanged suite computes nothing again) and recomputes a run whose
# inputs changed.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
pass() { echo "PASS: $*"; }
cat > r.yaml <<EOF2
name: res
case: $SRC/cases/frame6/case3.yaml
records:
EOF2
for s in 1 2 3 4 5 6 7 8 9 10 11 12; do
  echo "  - {synthetic: {pga: 300, duration: 10, dt: 0.01, seed: $s}}" >> r.yaml
done
echo "intensities: [0.5, 1]" >> r.yaml
"$MHF" suite r.yaml -o ref --jobs 1 >/dev/null
t0=$(date +%s%N); "$MHF" suite r.yaml -o time --jobs 2 >/dev/null; t1=$(date +%s%N)
full_ms=$(( (t1 - t0) / 1000000 ))
for round in 1 2 3; do
  rm -rf k
  for attempt in 1 2 3 4 5 6; do
    "$MHF" suite r.yaml -o k --resume --jobs 2 >/dev/null 2>&1 &
    pid=$!
    ms=$(( RANDOM % (full_ms / 2 + 20) + 5 ))
    sleep "$(printf '0.%03d' "$ms")"
    kill -9 $pid 2>/dev/null || true
    wait $pid 2>/dev/null || true
  done
  done_runs=$(find k/runs -name '*.run' 2>/dev/null | wc -l)
  "$MHF" suite r.yaml -o k --resume --jobs 2 >/dev/null
  if cmp -s ref/suite.csv k/suite.csv && cmp -s ref/suite.json k/suite.json; then
    pass "round $round: killed 6 times ($done_runs runs were done), resumed: byte-identical"
  else fail "round $round: resumed outputs differ"; fi
done
# an unchanged suite reuses every run: no run file is rewritten
touch -d '2000-01-01' k/runs/*/*.run
"$MHF" suite r.yaml -o k --resume >/dev/null
[ -z "$(find k/runs -name '*.run' -newer r.yaml)" ] && pass "--resume of a finished suite computes nothing" || fail "runs were recomputed"
cmp -s ref/suite.json k/suite.json && pass "... and writes the same outputs" || fail "outputs differ after a full resume"
# a changed input (a record's pga) is recomputed, the others reused
sed -i 's/pga: 300, duration: 10, dt: 0.01, seed: 3}/pga: 310, duration: 10, dt: 0.01, seed: 3}/' r.yaml
"$MHF" suite r.yaml -o k --resume >/dev/null
changed=$(find k/runs -name '*.run' -newer r.yaml | sed 's|.*/runs/||' | sort | tr '\n' ' ')
[ "$changed" = "synthetic-3@0.5/baseline.run synthetic-3@0.5/linear.run synthetic-3@0.5/nonlinear.run synthetic-3@1/baseline.run synthetic-3@1/linear.run synthetic-3@1/nonlinear.run " ] \
  && pass "a changed record is recomputed, only it" || fail "recomputed: $changed"
"$MHF" suite r.yaml -o fresh >/dev/null
cmp -s fresh/suite.json k/suite.json && pass "... giving the outputs of a fresh run" || fail "changed resume differs from fresh"
[ $fails -eq 0 ] || { echo "$fails failures"; exit 1; }
