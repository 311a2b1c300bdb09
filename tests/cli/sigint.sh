#!/usr/bin/env bash
# An interrupted run leaves no partial file (docs/robustness.md): SIGINT or
# SIGTERM while the outputs are being written removes the temporary files and
# exits 128 + the signal (130, 143); an interrupted re-run leaves the previous
# complete outputs as they were; an interruption during the computation
# leaves nothing.
set -u
# job control: background jobs keep the default SIGINT disposition (without
# it bash starts them with SIGINT ignored, and mhf leaves an ignored signal
# ignored)
set -m
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH"
fail=0
ok() { echo "PASS: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

# a SDOF in free vibration written every 1e-4 s for 100 s: a 100 MB
# nonlinear.csv, about a second of writing
cat > long.yaml <<'YAML'
structure: {mass: 1.0, stiffness: 39.478}
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 5, L: [1.0]}
initial: {displacement: [1.0]}
analysis: {duration: 100, output_dt: 0.0001}
YAML

# run_and_signal SIG OUTDIR WHEN: WHEN=write waits for a temporary file to
# appear, WHEN=compute signals after 0.1 s (before anything is written).
# Sets $rc and $seen (1 if a temporary file was seen before the signal).
run_and_signal() {
  local sig=$1 out=$2 when=$3
  "$MHF" run long.yaml --method nonlinear -o "$out" >stdout 2>stderr &
  local pid=$! t=0
  seen=0
  if [ "$when" = write ]; then
    while [ $t -lt 6000 ]; do # up to 60 s (sanitizer builds are slow)
      if compgen -G "$out/*.tmp.*" >/dev/null; then seen=1; break; fi
      kill -0 $pid 2>/dev/null || break
      sleep 0.01; t=$((t + 1))
    done
  else
    sleep 0.1
  fi
  kill -"$sig" $pid 2>/dev/null
  wait $pid; rc=$?
}

# 1. SIGINT while writing
run_and_signal INT out_int write
[ $seen -eq 1 ] && ok "a temporary file was being written when SIGINT came" \
  || bad "no temporary file seen before the run ended (rc $rc): the test did not interrupt a write"
[ $rc -eq 130 ] && ok "SIGINT: exit 130" || bad "SIGINT: exit $rc, want 130"
grep -q "mhf: interrupted" stderr && ok "SIGINT: says 'mhf: interrupted'" || bad "SIGINT: stderr: $(cat stderr)"
left=$(ls -A out_int 2>/dev/null)
[ -z "$left" ] && ok "SIGINT: nothing left in the output folder" || bad "SIGINT: left: $left"

# 2. SIGTERM while writing
run_and_signal TERM out_term write
[ $rc -eq 143 ] && ok "SIGTERM: exit 143" || bad "SIGTERM: exit $rc, want 143"
left=$(ls -A out_term 2>/dev/null)
[ -z "$left" ] && ok "SIGTERM: nothing left in the output folder" || bad "SIGTERM: left: $left"

# 3. an interrupted re-run keeps the previous complete outputs intact
"$MHF" run long.yaml --method nonlinear -o out_prev >/dev/null 2>&1 || bad "the complete run failed"
sum_before=$(cat out_prev/summary.json out_prev/nonlinear.csv | cksum)
run_and_signal INT out_prev write
[ $rc -eq 130 ] && ok "re-run: exit 130" || bad "re-run: exit $rc, want 130"
sum_after=$(cat out_prev/summary.json out_prev/nonlinear.csv | cksum)
[ "$sum_before" = "$sum_after" ] && ok "re-run: the previous outputs are unchanged" \
  || bad "re-run: the previous outputs changed"
tmps=$(ls -A out_prev | grep '\.tmp\.')
[ -z "$tmps" ] && ok "re-run: no temporary file left" || bad "re-run: left $tmps"

# 4. SIGINT during the computation
run_and_signal INT out_compute compute
[ $rc -eq 130 ] && ok "SIGINT while computing: exit 130" || bad "SIGINT while computing: exit $rc, want 130"
left=$(ls -A out_compute 2>/dev/null)
[ -z "$left" ] && ok "SIGINT while computing: nothing written" || bad "SIGINT while computing: left: $left"

rm -rf out_prev
exit $fail
