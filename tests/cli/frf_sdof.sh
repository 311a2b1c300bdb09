#!/usr/bin/env bash
# `mhf frf` on the SDOF family against E13 (1e-10 relative), columns as in
# the contract. The cases need no record to read for frf... but they name one,
# so the records folder is needed; a copy of the case without it is used.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
fails=0
for a in 0.05 0.15 0.30 0.40 0.50; do
  g=$(python3 -c "import math; print(repr($a*4*math.pi**2/0.2))")
  cat >"$SCRATCH/sdof_$a.yaml" <<YAML
name: sdof-$a
structure: {mass: [1.0], stiffness: [[39.47841760435743]]}
dampers: [{name: d1, law: mhf, mu: 0.2, gain: $g, L: [1.0]}]
excitation: {synthetic: {pga: 100, duration: 5, dt: 0.01}}
YAML
  "$MHF" frf "$SCRATCH/sdof_$a.yaml" -o "$SCRATCH/o_$a" --fmin 0.01 --fmax 3 --points 300 --log >/dev/null
  python3 - "$SCRATCH/o_$a/frf.csv" "$a" <<'PY' || fails=$((fails+1))
import csv, math, sys
rows = list(csv.reader(open(sys.argv[1]))); a = float(sys.argv[2])
assert rows[0] == ["f_hz", "abs_y1", "arg_y1", "abs_d_d1"], rows[0]
om = 2 * math.pi; worst = 0
for r in rows[1:]:
    W = 2 * math.pi * float(r[0])
    e13 = om**2 / math.sqrt((om**2 - W**2)**2 + (4 * a * om**2 / math.pi)**2)
    worst = max(worst, abs(float(r[1]) * om**2 - e13) / e13)
ok = worst <= 1e-10 and len(rows) == 301
print(("PASS" if ok else "FAIL") + ": alpha %.2f frf vs E13: worst %.3g (tol 1e-10)" % (a, worst))
sys.exit(0 if ok else 1)
PY
done
echo "$((5-fails)) passed, $fails failed"
[ $fails -eq 0 ]
