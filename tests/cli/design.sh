#!/usr/bin/env bash
# mhf design (docs/design.md) on the frame of MODEL.md 6.2 under the
# synthetic motion (cases/frame6/demo.yaml: no downloaded data), checked by
# running the design.yaml it writes through `mhf run` / `mhf show` and
# measuring the target on their outputs: a linear drift design (the linear
# drift of the designed case equals the target), a nonlinear one (the
# stepper's drift within 0.5 %), a non-monotone acceleration target (the
# smallest factor: every smaller factor of a fine sweep misses it), a
# zeta target, the stiffness distribution, an unreachable target (exit 1,
# one line, feasible false) and bad arguments (exit 2).
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH"
CASE="$SRC/cases/frame6/demo.yaml"
H=350,350,350,350,350,350
"$MHF" design "$CASE" --target drift=0.004 --storey-heights $H -o lin >lin.txt
"$MHF" run lin/design.yaml -o lin_run >/dev/null 2>&1
"$MHF" design "$CASE" --target drift=0.006 --storey-heights $H --method nonlinear -o nl >nl.txt
"$MHF" run nl/design.yaml -o nl_run >/dev/null 2>&1
"$MHF" design "$CASE" --target a6=200 -o acc >acc.txt
"$MHF" design "$CASE" --target zeta1=0.12 --distribution stiffness -o zeta >zeta.txt
"$MHF" show zeta/design.yaml --json >zeta_show.json
"$MHF" design "$CASE" --target base_shear=2500 --distribution uniform -o bs >/dev/null
"$MHF" run bs/design.yaml -o bs_run --method linear >/dev/null 2>&1
set +e
"$MHF" design "$CASE" --target drift=0.0005 --storey-heights $H -o unreach >unreach.txt 2>unreach.err
rc=$?
set -e
if [ $rc -ne 1 ] || [ "$(wc -l <unreach.err)" -ne 1 ]; then
  echo "FAIL: unreachable target: exit $rc (want 1), stderr:"; cat unreach.err; exit 1
fi
echo "PASS: unreachable target: exit 1, $(cat unreach.err)"
if [ -e unreach/design.yaml ]; then echo "FAIL: design.yaml written for an unreachable target"; exit 1; fi
python3 - "$CASE" <<'PY'
import csv, json, math, sys
fails = 0
def check(ok, what):
    global fails
    fails += 0 if ok else 1
    print(("PASS: " if ok else "FAIL: ") + what)
H = [350.0] * 6
def drift(csvpath):
    rows = list(csv.DictReader(open(csvpath)))
    best = 0.0
    for r in rows:
        y = [float(r["y%d" % i]) for i in range(1, 7)]
        for i in range(6):
            best = max(best, abs(y[i] - (y[i - 1] if i else 0.0)) / H[i])
    return best
keys = ["target", "method", "distribution", "scale", "gains", "achieved", "feasible",
        "reachable", "evaluations"]
d = json.load(open("lin/design.json"))
check(list(d.keys()) == keys, "design.json keys exactly %s" % keys)
check(d["feasible"] is True and d["target"] == {"key": "drift", "value": 0.004}, "linear design: feasible, target echoed")
g = d["gains"]
check(len(g) == 12 and all(abs(v - d["scale"] * 490.5) <= 1e-12 * v for v in g.values()),
      "as-given: every gain is scale x 490.5")
dl, dn = drift("lin_run/linear.csv"), drift("lin_run/nonlinear.csv")
check(abs(dl - 0.004) <= 1e-6 * 0.004, "mhf run of design.yaml: linear drift %.9g = target 0.004" % dl)
check(abs(dn - d["achieved"]["nonlinear"]) <= 1e-12 * dn, "achieved.nonlinear %.9g = the run's nonlinear drift %.9g" % (d["achieved"]["nonlinear"], dn))
check(abs(d["achieved"]["linear"] - dl) <= 1e-12 * dl, "achieved.linear = the run's linear drift")
lo, hi = d["reachable"]
check(lo < 0.004 < hi, "reachable [%g, %g] holds the target" % (lo, hi))

d = json.load(open("nl/design.json"))
dn = drift("nl_run/nonlinear.csv")
check(d["feasible"] is True and d["method"] == "nonlinear", "nonlinear design: feasible")
check(abs(dn - 0.006) <= 0.005 * 0.006, "mhf run of design.yaml: nonlinear drift %.9g within 0.5 %% of 0.006" % dn)

d = json.load(open("acc/design.json"))
txt = open("acc.txt").read()
check(d["feasible"] and "not monotone" in txt, "a6 target: feasible, the search says a6 is not monotone")
s_acc = d["scale"]
check(abs(d["achieved"]["linear"] - 200) <= 1e-6 * 200, "a6 linear at the design %.9g = 200" % d["achieved"]["linear"])
json.dump(s_acc, open("acc_scale.json", "w"))

d = json.load(open("zeta/design.json"))
z = json.load(open("zeta_show.json"))["zeta_equivalent"][0]
check(abs(z - 0.12) <= 1e-6 * 0.12, "mhf show of design.yaml: zeta_equivalent[0] %.9g = 0.12" % z)
check(d["achieved"]["nonlinear"] is None, "zeta: no nonlinear value (null)")
# stiffness distribution: g_i proportional to L_i K L_i^T
K = [[3223, -2334, 307.8, -31.6, 3, 1.7], [-2334, 3655, -1777, 262.8, -25.4, 2.7],
     [307.8, -1777, 2892, -1605, 222.6, -20.9], [-31.6, 262.8, -1605, 2454, -1263, 179.8],
     [3, -25.4, 222.6, -1263, 2045, -981.8], [1.7, 2.7, -20.9, 179.8, -981.8, 817.8]]
def lkl(j):
    c = 0.734718 if j == 0 else 0.794406
    L = [0.0] * 6
    L[j] = c
    if j:
        L[j - 1] = -c
    return sum(L[a] * K[a][b] * L[b] for a in range(6) for b in range(6))
g = d["gains"]
ratios = [g["s%da" % (j + 1)] / lkl(j) for j in range(6)]
check(max(ratios) - min(ratios) <= 1e-12 * max(ratios), "stiffness distribution: g_i / (L_i K L_i^T) the same for every storey")

d = json.load(open("bs/design.json"))
sm = json.load(open("bs_run/summary.json"))
check(len(set(d["gains"].values())) == 1, "uniform distribution: one gain")
check(abs(d["achieved"]["linear"] - 2500) <= 1e-6 * 2500, "base shear design: linear %.9g = 2500" % d["achieved"]["linear"])

d = json.load(open("unreach/design.json"))
check(d["feasible"] is False and d["reachable"][0] > 0.0005, "unreachable: feasible false, reachable from %g > 0.0005" % d["reachable"][0])
print("%d failed" % fails)
sys.exit(1 if fails else 0)
PY
# the smallest factor: a fine sweep below the a6 design never meets 200
S=$(cat acc_scale.json)
"$MHF" design "$CASE" --target a6=200 --sweep 0:$S:25 -o acc_sweep >/dev/null
python3 - "$S" <<'PY'
import csv, sys
s = float(sys.argv[1])
rows = [r for r in csv.DictReader(open("acc_sweep/design_sweep.csv")) if r["method"] == "linear"]
hdr = open("acc_sweep/design_sweep.csv").readline().strip().split(",")
want = ["scale", "method"] + ["y%d" % i for i in range(1, 7)] + ["a%d" % i for i in range(1, 7)]
want += ["d_s%d%s" % (j, x) for j in range(1, 7) for x in "ab"] + ["f_s%d%s" % (j, x) for j in range(1, 7) for x in "ab"]
want += ["base_shear"]
ok = hdr == want
print(("PASS" if ok else "FAIL") + ": design_sweep.csv columns")
below = [float(r["a6"]) for r in rows if float(r["scale"]) < s * (1 - 1e-9)]
ok2 = len(below) == 24 and min(below) > 200
print(("PASS" if ok2 else "FAIL") + ": a6 > 200 at the 24 sweep factors below the design (%.6g): min %.6g" % (s, min(below)))
sys.exit(0 if ok and ok2 else 1)
PY
# the trade-off pictures
"$MHF" design "$CASE" --target drift=0.004 --storey-heights $H --sweep 1:10:3 --plot -o pic >/dev/null
for b in design_drift design_acceleration design_base_shear design_force; do
  for e in png svg; do
    if [ ! -s pic/$b.$e ]; then echo "FAIL: --plot did not draw $b.$e"; exit 1; fi
  done
done
echo "PASS: --sweep --plot draws the drift, acceleration, base shear and force curves"
# bad arguments: exit 2, one line
for args in "--target drift=0.004" "--target foo=1" "--target y7=1" "--target drift=-1 --storey-heights $H" \
            "--target y6=1 --suite s.yaml" "--target drift=0.01 --storey-heights 350,350" \
            "--target y6=1 --distribution even" "--target y6=1 --sweep 3:1:4" "--target y6=1 --method both"; do
  set +e
  "$MHF" design "$CASE" $args -o bad >/dev/null 2>err.txt
  rc=$?
  set -e
  if [ $rc -ne 2 ] || [ "$(wc -l <err.txt)" -ne 1 ]; then
    echo "FAIL: design $args: exit $rc (want 2)"; cat err.txt; exit 1
  fi
  echo "PASS: design $args: $(cat err.txt)"
done
if [ -e bad/design.json ]; then echo "FAIL: output written for bad arguments"; exit 1; fi
echo "all passed"
