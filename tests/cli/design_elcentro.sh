#!/usr/bin/env bash
# The shipped spectrum and the README's design example on the shared El
# Centro record (skipped when ../shared/data/records is absent):
# cases/spectra/elcentro_mhf.yaml gives 1200 rows with psa = omega^2 sd and
# the alpha = 0 linear and nonlinear spectra within 0.5 % of each other
# (both are the elastic oscillator); Case III's nonlinear drift design
# meets 0.007 on `mhf run` of its design.yaml within 0.5 %.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}" "${RECORDS:?}"
if [ ! -d "$RECORDS" ]; then echo "SKIP: $RECORDS is absent"; exit 77; fi
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH"
"$MHF" spectrum "$SRC/cases/spectra/elcentro_mhf.yaml" --records "$RECORDS" --jobs 2 -o sp >/dev/null
H=350,350,350,350,350,350
"$MHF" design "$SRC/cases/frame6/case3.yaml" --records "$RECORDS" --target drift=0.007 \
  --storey-heights $H --method nonlinear -o ds >/dev/null
"$MHF" run ds/design.yaml -o ds_run >/dev/null 2>&1
python3 - <<'PY'
import csv, json, math, sys
fails = 0
def check(ok, what):
    global fails
    fails += 0 if ok else 1
    print(("PASS: " if ok else "FAIL: ") + what)
rows = list(csv.DictReader(open("sp/spectrum.csv")))
check(len(rows) == 1200, "1200 rows (100 periods x 6 alpha x 2 methods)")
check(all(float(r["psa"]) == (2 * math.pi / float(r["period"])) ** 2 * float(r["sd"]) for r in rows),
      "psa = omega^2 sd exactly")
el = [float(r["ratio"]) for r in rows if r["method"] == "linear" and float(r["parameter"]) == 0]
check(len(el) == 100 and max(abs(x - 1) for x in el) <= 0.005,
      "alpha 0: linear and nonlinear sd within 0.5 %% (worst %.4g)" % max(abs(x - 1) for x in el))
d = json.load(open("ds/design.json"))
best = 0.0
for r in csv.DictReader(open("ds_run/nonlinear.csv")):
    y = [float(r["y%d" % i]) for i in range(1, 7)]
    best = max(best, max(abs(y[i] - (y[i - 1] if i else 0.0)) / 350.0 for i in range(6)))
check(d["feasible"] and abs(best - 0.007) <= 0.005 * 0.007,
      "Case III nonlinear design: mhf run's drift %.6g within 0.5 %% of 0.007 (factor %.6g)" % (best, d["scale"]))
sys.exit(1 if fails else 0)
PY
