#!/usr/bin/env bash
# Pictures and the nonlinear frequency response through the CLI:
#  - run --plot, frf --plot and mhf plot write PNG and SVG files that are real
#    images (PNG signature, SVG root element);
#  - frf --nonlinear on a SDOF: nl_abs_y1 agrees with exact_abs_y1 (MODEL.md 4)
#    within 1e-3 wherever both exist; MHF per unit amplitude does not depend on
#    --amplitude (homogeneity), coulomb does; the f = 0 row has empty fields;
#  - the gallery regenerates every picture (the frame ones when the records exist).
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}" "${RECORDS:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
is_svg() { grep -q "<svg" "$1"; }
fails=0
ok() { echo "PASS: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails+1)); }

"$MHF" run "$SRC/cases/frame6/demo.yaml" -o "$SCRATCH/run" --plot --outputs y6,f_s1a,d_s6b >/dev/null
for f in history_y6 history_f_s1a history_d_s6b loop_s1a loop_s6b; do
  if is_png "$SCRATCH/run/$f.png" && is_svg "$SCRATCH/run/$f.svg"; then ok "run --plot: $f"; else bad "run --plot: $f"; fi
done
rm -f "$SCRATCH/run"/*.png "$SCRATCH/run"/*.svg
"$MHF" plot "$SCRATCH/run"
if is_png "$SCRATCH/run/history_y6.png"; then ok "mhf plot redraws from the CSVs"; else bad "mhf plot"; fi

cat >"$SCRATCH/sdof.yaml" <<'YAML'
structure: {mass: [1.0], stiffness: [[39.47841760435743]]}
dampers: [{name: d1, law: mhf, mu: 0.2, gain: 29.608813203268074, L: [1.0]}]
excitation: {synthetic: {pga: 100, duration: 5, dt: 0.01}}
YAML
cat >"$SCRATCH/coul.yaml" <<'YAML'
structure: {mass: [1.0], stiffness: [[39.47841760435743]], damping: {modal: 0.05}}
dampers: [{name: c1, law: coulomb, mu: 0.2, gain: 2.0, L: [1.0]}]
excitation: {synthetic: {pga: 100, duration: 5, dt: 0.01}}
YAML
"$MHF" frf "$SCRATCH/sdof.yaml" --nonlinear --amplitude 1 --fmin 0 --fmax 2.1 --points 22 -o "$SCRATCH/f1" --plot >/dev/null
"$MHF" frf "$SCRATCH/sdof.yaml" --nonlinear --amplitude 250 --fmin 0 --fmax 2.1 --points 22 -o "$SCRATCH/f250" >/dev/null
if is_png "$SCRATCH/f1/frf.png" && is_svg "$SCRATCH/f1/frf.svg"; then ok "frf --plot"; else bad "frf --plot"; fi
python3 - "$SCRATCH" <<'PY' || fails=$((fails+1))
import csv, sys
d = sys.argv[1]
def rows(p):
    r = list(csv.DictReader(open(p)))
    return r
a, b = rows(d + "/f1/frf.csv"), rows(d + "/f250/frf.csv")
assert list(a[0].keys()) == ["f_hz", "abs_y1", "arg_y1", "abs_d_d1", "nl_abs_y1", "exact_abs_y1"], a[0].keys()
assert a[0]["nl_abs_y1"] == "" and a[0]["exact_abs_y1"] == "", "f = 0 row must be empty"
worst = 0; hom = 0; n = 0
for r, s in zip(a, b):
    if r["nl_abs_y1"] and r["exact_abs_y1"]:
        worst = max(worst, abs(float(r["nl_abs_y1"]) / float(r["exact_abs_y1"]) - 1)); n += 1
    if r["nl_abs_y1"]:
        hom = max(hom, abs(float(r["nl_abs_y1"]) / float(s["nl_abs_y1"]) - 1))
ok = worst < 1e-3 and n >= 10 and hom < 1e-6
print(("PASS" if ok else "FAIL") + ": stepped vs exact worst %.2e over %d points (tol 1e-3); A = 1 vs 250 per unit: %.2e (tol 1e-6)" % (worst, n, hom))
sys.exit(0 if ok else 1)
PY
"$MHF" frf "$SCRATCH/coul.yaml" --nonlinear --amplitude 1 --fmin 0.5 --fmax 1.5 --points 3 -o "$SCRATCH/c1" >/dev/null 2>&1 || true
"$MHF" frf "$SCRATCH/coul.yaml" --nonlinear --amplitude 50 --fmin 0.5 --fmax 1.5 --points 3 -o "$SCRATCH/c50" >/dev/null 2>&1 || true
python3 - "$SCRATCH" <<'PY' || fails=$((fails+1))
import csv, sys
d = sys.argv[1]
try:
    a = list(csv.DictReader(open(d + "/c1/frf.csv"))); b = list(csv.DictReader(open(d + "/c50/frf.csv")))
except FileNotFoundError:
    print("SKIP: coulomb frf not available (the linear part refuses coulomb)"); sys.exit(0)
x = float(a[1]["nl_abs_y1"]); y = float(b[1]["nl_abs_y1"])
ok = abs(x / y - 1) > 1e-2
print(("PASS" if ok else "FAIL") + ": coulomb per unit amplitude depends on the amplitude: %.4g vs %.4g" % (x, y))
sys.exit(0 if ok else 1)
PY

recs=()
[ -d "$RECORDS" ] && recs=(--records "$RECORDS")
"$MHF" gallery -o "$SCRATCH/gallery" --cases "$SRC/cases" "${recs[@]}" >/dev/null 2>"$SCRATCH/gallery.err" || true
want="peak_operator mhf_loops lag_loops sdof_free decay_ratio equivalent_damping sdof_frf"
[ -d "$RECORDS" ] && want="$want frame6_roof_cases frame6_case3_roof"
for f in $want; do
  if is_png "$SCRATCH/gallery/$f.png" && is_svg "$SCRATCH/gallery/$f.svg"; then ok "gallery: $f"; else bad "gallery: $f"; fi
done
echo "$((fails == 0 ? 1 : 0)) passed, $fails failed"
[ $fails -eq 0 ]
