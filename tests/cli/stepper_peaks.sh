#!/usr/bin/env bash
# summary.json's nonlinear peaks are the maxima of the continuous response
# (issue 19): they do not change with analysis.output_dt (a multiple of the
# step), they are at least every printed row, and "peak_times" sits beside
# "peaks" with the same keys, for both methods. On the code before issue
# 19 the peaks were the rows' maxima, which change with output_dt.
set -eu
: "${MHF:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH"
# a piecewise-linear record (dt 0.02 s, 20 s) written here: no shared data
/usr/bin/python3 - <<'PY'
import math
with open("rec.txt", "w") as f:
    for k in range(1001):
        t = 0.02 * k
        env = (1 - math.exp(-t / 0.5)) * math.exp(-t / 6.0)
        a = env * (300 * math.sin(2 * math.pi * 1.3 * t) + 250 * math.sin(2 * math.pi * 4.7 * t + 1.9)
                   + 150 * math.sin(2 * math.pi * 11.0 * t + 0.3))
        f.write("%.10g\n" % a)
PY
# k = 900 and a brace of 2000: the fastest mode T = 0.117 s, the automatic
# step 0.02 / 18 s (T / 100 divides the record step); output every 9, 36,
# 90 steps or at the record step; a braced friction damper (coulomb) and a
# viscous one
for od in none 0.01 0.04 0.1; do
  extra=""
  [ "$od" != none ] && extra=", output_dt: $od"
  cat > "case_$od.yaml" <<YAML
name: sdof
units: {force: N, length: cm, time: s}
structure: {mass: 1, stiffness: 900, damping: {modal: 0.02}}
dampers:
  - {name: b, law: coulomb, mu: 1, gain: 20, brace_stiffness: 2000, L: [1]}
  - {name: v, law: viscous, gain: 0.5, L: [1]}
excitation:
  ground: {record: rec.txt, dt: 0.02, format: single}
analysis: {duration: 22$extra}
YAML
  "$MHF" run "case_$od.yaml" -o "out_$od" >/dev/null 2>&1 || { echo "FAIL: mhf run case_$od.yaml"; exit 1; }
done
/usr/bin/python3 - <<'PY'
import csv, json, sys
fails = 0
def check(what, cond):
    global fails
    print(("PASS: " if cond else "FAIL: ") + what)
    fails += 0 if cond else 1
runs = {od: json.load(open("out_%s/summary.json" % od)) for od in ("none", "0.01", "0.04", "0.1")}
ref = runs["none"]["nonlinear"]
check("the step is 0.02 / 18 s", abs(ref["dt_step"] - 0.02 / 18) < 1e-15)
for od, s in runs.items():
    nl = s["nonlinear"]
    check("output_dt %s: the same step" % od, nl["dt_step"] == ref["dt_step"])
    check("output_dt %s: the same peaks" % od, nl["peaks"] == ref["peaks"])
    check("output_dt %s: the same peak times" % od, nl["peak_times"] == ref["peak_times"])
    for part in ("linear", "nonlinear"):
        pk, pt = s[part]["peaks"], s[part].get("peak_times")
        check("%s %s: peak_times beside peaks, same keys and lengths" % (od, part),
              pt is not None and sorted(pt) == sorted(pk) and all(len(pt[k]) == len(pk[k]) for k in pk))
        check("%s %s: peak times inside the response" % (od, part),
              all(0 <= t <= s["duration"] + 1e-9 for k in pt for t in pt[k]))
    rows = list(csv.reader(open("out_%s/nonlinear.csv" % od)))
    hdr, vals = rows[0], [[float(x) for x in r] for r in rows[1:]]
    cols = {"displacement": ["y1"], "absolute_acceleration": ["a1"],
            "damper_deformation": ["d_b", "d_v"], "damper_force": ["f_b", "f_v"]}
    for key, names in cols.items():
        for j, name in enumerate(names):
            c = hdr.index(name)
            rmax = max(abs(r[c]) for r in vals)
            check("%s: peak %s >= every row (%.9g >= %.9g)" % (od, name, nl["peaks"][key][j], rmax),
                  nl["peaks"][key][j] >= rmax * (1 - 1e-12))
# the rows' maxima (the peaks of the code before) do change with the grid
def rowmax(od, name):
    r = list(csv.reader(open("out_%s/nonlinear.csv" % od)))
    c = r[0].index(name)
    return max(abs(float(x[c])) for x in r[1:])
check("the rows' maxima of y1 depend on output_dt", len({rowmax(od, "y1") for od in runs}) > 1)
print("%d failed" % fails)
sys.exit(1 if fails else 0)
PY
