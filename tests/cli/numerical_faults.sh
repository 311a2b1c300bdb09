#!/usr/bin/env bash
# Numerical faults in `mhf run` (docs/robustness.md):
#  1. an undamped natural frequency on an FFT bin: exit 1, one line naming
#     the mode and the frequency, no output files;
#  2. an energy balance error above 1e-3: a warning on stderr and in
#     summary.json (and none when the step is fine enough);
#  3. overflow: a record scaled by 1e300 (and an initial state of 1e300)
#     either runs with every output finite or is exit 1 naming what
#     overflowed, with no output files; never NaN, Inf or null in a file.
#  4. a mode left undamped but for rounding (a ring of four masses, dampers
#     on two opposite ones, at the nodes of one of its modes): the linear
#     run warns, naming the mode, and takes a padding of the record's
#     length, not the longest the FFT allows (1e34 s asked: 85 s of run
#     for a wrap-around error of the same order).
# (A friction solve that does not converge: tests/unit/test_numerical_faults.c,
# through the stepper's test hook.)
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH"
fail=0
ok() { echo "PASS: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

# a pulse record: 5 s at dt = 0.01
python3 -c "
import math
print('0.0')
for k in range(1, 500):
    print('%.6f' % (math.sin(2 * math.pi * 3.3 * k * 0.01) * math.exp(-k * 0.01)))" > pulse.txt

# ---- 1. a natural frequency on a bin ----
# N = 1000 samples of 0.01 s (duration 9.99 s, no padding): bins every 0.1 Hz.
# M = I, modes at 0.55 Hz (between bins) and 2 Hz (bin 20), no damping.
python3 -c "
import math
w1 = 2 * math.pi * 0.55; w2 = 2 * math.pi * 2.0
a = (w1 * w1 + w2 * w2) / 2; b = (w1 * w1 - w2 * w2) / 2
print('structure: {mass: [1.0, 1.0], stiffness: [[%r, %r], [%r, %r]]}' % (a, b, b, a))
print('excitation:\n  ground: {record: pulse.txt, dt: 0.01}')
print('analysis: {duration: 9.99, pad: 0}')" > on_bin.yaml
"$MHF" run on_bin.yaml --method linear -o out_bin >stdout 2>stderr; rc=$?
err=$(cat stderr)
[ $rc -eq 1 ] && ok "mode on a bin: exit 1" || bad "mode on a bin: exit $rc, want 1 ($err)"
[ "$(wc -l <stderr)" -eq 1 ] && ok "mode on a bin: one line" || bad "mode on a bin: $(wc -l <stderr) lines"
echo "$err" | grep -Eq "^mhf: the system matrix is singular at f = 2 Hz \(W = 12.566[0-9]* rad/s.*\): undamped mode 2 \(f = 2 Hz\) falls on this frequency$" \
  && ok "mode on a bin: names mode 2 and 2 Hz: $err" || bad "mode on a bin: message: $err"
[ -z "$(ls -A out_bin 2>/dev/null)" ] && ok "mode on a bin: no output files" || bad "mode on a bin: left $(ls out_bin)"
# the same structure off the bins (10.07 s: N = 1008, bins every 1/10.08 Hz) runs
sed 's/duration: 9.99/duration: 10.07/' on_bin.yaml > off_bin.yaml
"$MHF" run off_bin.yaml --method linear -o out_off >/dev/null 2>stderr && ok "off the bins the same structure runs" \
  || bad "off the bins: $(cat stderr)"

# ---- 2. the energy balance warning ----
for dt in 0.01 0.0005; do
  cat > energy_$dt.yaml <<YAML
structure: {mass: 1.0, stiffness: 39.478}
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 10, L: [1.0]}
excitation:
  synthetic: {pga: 100, duration: 4, dt: 0.01, seed: 3}
analysis: {duration: 6, dt: $dt}
YAML
  "$MHF" run energy_$dt.yaml --method nonlinear -o out_e$dt >stdout 2>stderr; rc=$?
  [ $rc -eq 0 ] || bad "energy dt $dt: exit $rc: $(cat stderr)"
  python3 - out_e$dt/summary.json "$dt" stderr <<'PY' || fail=1
import json, re, sys
s = json.load(open(sys.argv[1])); dt = float(sys.argv[2]); err = open(sys.argv[3]).read()
e = s["nonlinear"]["energy_balance_error"]
w = [x for x in s["warnings"] if "energy balance error" in x]
line = [l for l in err.splitlines() if l.startswith("mhf: warning: the nonlinear energy balance error")]
if dt == 0.01:
    ok = e > 1e-3 and len(w) == 1 and len(line) == 1 and ("%.3g" % e) in w[0] and w[0] in line[0]
    print("%s: step %g: energy balance error %.3g > 1e-3: warned in summary.json and on stderr: %s"
          % ("PASS" if ok else "FAIL", dt, e, w))
else:
    ok = e < 1e-3 and not w and not line
    print("%s: step %g: energy balance error %.3g < 1e-3: no warning" % ("PASS" if ok else "FAIL", dt, e))
sys.exit(0 if ok else 1)
PY
done

# ---- 3. overflow ----
check_overflow() { # NAME METHOD: exit 0 with finite files, or exit 1 'overflowed' and no files
  local name=$1 method=$2 out=out_$1_$2
  "$MHF" run $name.yaml --method $method -o $out >stdout 2>stderr; local rc=$?
  local err; err=$(cat stderr)
  if [ $rc -eq 0 ]; then
    python3 - $out <<'PY' && ok "$name ($method): ran, every output finite" || { bad "$name ($method): non-finite output"; }
import glob, json, math, sys
bad = 0
for f in glob.glob(sys.argv[1] + "/*.csv"):
    for row in open(f).read().splitlines()[1:]:
        for x in row.split(","):
            v = float(x)
            if not math.isfinite(v):
                bad += 1
def walk(x):
    global bad
    if isinstance(x, dict):
        for k, v in x.items():
            if k in ("correlation", "ratio"):  # null means undefined there (0/0), not overflow
                continue
            walk(v)
    elif isinstance(x, list):
        for v in x: walk(v)
    elif x is None or (isinstance(x, float) and not math.isfinite(x)):
        bad += 1
walk(json.load(open(sys.argv[1] + "/summary.json")))
sys.exit(1 if bad else 0)
PY
  elif [ $rc -eq 1 ] && echo "$err" | grep -Eq "^mhf: the (linear|nonlinear) response overflowed: " && [ "$(wc -l <stderr)" -eq 1 ]; then
    ok "$name ($method): refused: $err"
    [ -z "$(ls -A $out 2>/dev/null)" ] && ok "$name ($method): no output files" || bad "$name ($method): left $(ls $out)"
  else
    bad "$name ($method): exit $rc: $err"
  fi
}
cat > scaled.yaml <<'YAML'
structure: {mass: 1.0, stiffness: 39.478, damping: {modal: 0.05}}
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 10, L: [1.0]}
excitation:
  ground: {record: pulse.txt, dt: 0.01, scale: 1e300}
analysis: {duration: 6}
YAML
cat > big_initial.yaml <<'YAML'
structure: {mass: [1.0, 1.0], stiffness: [[200, -100], [-100, 100]], damping: {modal: 0.05}}
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 10, L: [1, 0]}
initial: {displacement: [1e300, -1e300]}
analysis: {duration: 3}
YAML
for name in scaled big_initial; do
  for method in linear nonlinear both; do check_overflow $name $method; done
done
# ---- 4. a mode undamped but for rounding ----
cat > ring4.yaml <<'YAML'
structure:
  mass: [1.0, 1.0, 1.0, 1.0]
  stiffness:
    - [1050.0, -500.0, 0.0, -500.0]
    - [-500.0, 1050.0, -500.0, 0.0]
    - [0.0, -500.0, 1050.0, -500.0]
    - [-500.0, 0.0, -500.0, 1050.0]
dampers:
  - {name: d0, law: mhf, mu: 0.2, gain: 90, L: {1: 1}}
  - {name: d1, law: mhf, mu: 0.2, gain: 90, L: {3: 1}}
excitation:
  synthetic: {pga: 100, duration: 10, dt: 0.01, direction: [1.0, 0.5, 0.25, 0.125]}
YAML
"$MHF" run ring4.yaml --method linear -o out_ring4 >stdout 2>stderr; rc=$?
if [ $rc -eq 0 ] && python3 - out_ring4/summary.json stderr <<'PY'; then
import json, sys
top = json.load(open(sys.argv[1])); s = top["linear"]; err = open(sys.argv[2]).read()
w = [x for x in top["warnings"] if "least damped mode (5.157" in x and "not padded for" in x]
ok = w and "mhf: warning: " + w[0] in err and s["pad_s"] < 1000 and s["nfft"] < 100000
print("ring4: pad %g s, nfft %d, warning %s" % (s["pad_s"], s["nfft"], w))
sys.exit(0 if ok else 1)
PY
  ok "a mode undamped but for rounding: warned, naming it, padding of the record's order"
else
  bad "a mode undamped but for rounding: exit $rc: $(head -c 300 stderr)"
fi
exit $fail
