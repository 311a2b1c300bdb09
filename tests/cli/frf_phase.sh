#!/usr/bin/env bash
# `mhf frf` phases: an undamped 2-DOF model (no dampers, no C) has a real
# response, negative between and above its natural frequencies; every
# solver must write the same phase there (pi, never -pi: arg in (-pi, pi],
# a zero imaginary part counted as +0) and the same magnitudes.
set -eu
: "${MHF:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cat >"$SCRATCH/und.yaml" <<'YAML'
name: undamped
units: {force: kN, length: cm, time: s}
structure:
  mass: [1, 1]
  stiffness:
    - [2, -1]
    - [-1, 1]
excitation:
  synthetic: {pga: 100, duration: 10, dt: 0.01}
YAML
for s in direct modal; do
  "$MHF" frf "$SCRATCH/und.yaml" --solver "$s" --fmin 0 --fmax 0.5 --points 101 \
    -o "$SCRATCH/o_$s" >/dev/null
done
python3 - "$SCRATCH/o_direct/frf.csv" "$SCRATCH/o_modal/frf.csv" <<'PY'
import csv, math, sys
a = list(csv.reader(open(sys.argv[1])))
b = list(csv.reader(open(sys.argv[2])))
assert a[0] == b[0] == ["f_hz", "abs_y1", "arg_y1", "abs_y2", "arg_y2"], a[0]
worst_abs = worst_arg = 0.0
negatives = 0
for ra, rb in zip(a[1:], b[1:]):
    for c in (1, 3):
        x, y = float(ra[c]), float(rb[c])
        worst_abs = max(worst_abs, abs(x - y) / max(abs(x), 1e-300))
        p, q = float(ra[c + 1]), float(rb[c + 1])
        for v in (p, q):
            assert -math.pi < v <= math.pi, v
        negatives += abs(p) > 3
        worst_arg = max(worst_arg, abs(p - q))
ok = len(a) == 102 and worst_abs <= 1e-9 and worst_arg <= 1e-9 and negatives > 20
print(("PASS" if ok else "FAIL") + ": undamped 2-DOF, direct vs modal: magnitudes %.3g, "
      "phases %.3g apart, %d phases of pi" % (worst_abs, worst_arg, negatives))
sys.exit(0 if ok else 1)
PY
