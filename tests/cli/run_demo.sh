#!/usr/bin/env bash
# The README's main job: `mhf run cases/frame6/demo.yaml` (synthetic motion,
# no downloaded data) writes the contract's summary.json and CSV files.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
"$MHF" --version | grep -q '^mhf '
"$MHF" --help | grep -q 'usage: mhf'
for c in run show frf; do "$MHF" $c --help | grep -q "usage: mhf $c"; done
set +e
"$MHF" frobnicate 2>/dev/null; [ $? -eq 2 ] || { echo "FAIL: unknown command must exit 2"; exit 1; }
"$MHF" run 2>/dev/null; [ $? -eq 2 ] || { echo "FAIL: run without a case must exit 2"; exit 1; }
set -e
"$MHF" run "$SRC/cases/frame6/demo.yaml" -o "$SCRATCH/demo" >"$SCRATCH/stdout"
grep -q "peak" "$SCRATCH/stdout"
python3 - "$SCRATCH/demo" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
fails = 0
def check(what, cond):
    global fails
    print(("PASS: " if cond else "FAIL: ") + what)
    fails += 0 if cond else 1
check("summary keys", all(k in s for k in ("case", "n", "dampers", "dt")))
check("n = 6, 12 dampers", s["n"] == 6 and len(s["dampers"]) == 12)
lin = s["linear"]
check("linear keys", lin["linearization"] == "hysteretic" and lin["pad_s"] > 0 and 0 <= lin["padding_energy_fraction"] < 1e-3)
for part in [p for p in ("linear", "nonlinear") if p in s and "peaks" in s[p]]:
    pk = s[part]["peaks"]
    check(part + " peaks keys and lengths", len(pk["displacement"]) == 6 and len(pk["absolute_acceleration"]) == 6
          and len(pk["damper_deformation"]) == 12 and len(pk["damper_force"]) == 12)
rows = list(csv.reader(open(d + "/linear.csv")))
hdr = rows[0]
want = ["t"] + ["y%d" % i for i in range(1, 7)] + ["a%d" % i for i in range(1, 7)]
for n in s["dampers"]:
    want += ["d_" + n, "f_" + n]
check("linear.csv header", hdr == want)
dur = s["duration"]; dt = s["dt"]
check("one row per sample over the duration", len(rows) - 1 == int(math.floor(dur / dt + 1e-9)) + 1)
vals = [[float(x) for x in r] for r in rows[1:]]
check("t column is k dt", all(abs(r[0] - k * dt) <= 1e-9 * max(1, k * dt) for k, r in enumerate(vals)))
pk = max(abs(r[6]) for r in vals)
# the summary's peak is the continuous response's maximum (docs/linear.md):
# at least every row's, and close to it for this well-sampled roof
check("peak roof displacement in summary: at least the CSV's, within 1e-3",
      pk * (1 - 1e-12) <= lin["peaks"]["displacement"][5] <= pk * (1 + 1e-3))
check("all finite", all(math.isfinite(x) for r in vals for x in r))
if "nonlinear" in s:
    nl = s["nonlinear"]
    check("nonlinear energy balance < 1e-3", nl["energy_balance_error"] < 1e-3)
    check("nonlinear per damper", len(nl["energy_dissipated"]) == 12 and len(nl["stick_fraction"]) == 12)
    rows2 = list(csv.reader(open(d + "/nonlinear.csv")))
    check("nonlinear.csv header equals linear.csv", rows2[0] == hdr)
    c = s["comparison"]
    check("comparison peaks", len(c["peaks"]["displacement"]) == 6 and "ratio" in c["peaks"]["displacement"][0])
    check("comparison histories", "nrms" in c["histories"]["y6"] and "correlation" in c["histories"]["y6"])
print("%d passed, %d failed" % (0 if fails else 1, fails))
sys.exit(1 if fails else 0)
PY
