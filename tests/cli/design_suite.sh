#!/usr/bin/env bash
# mhf design --suite (docs/design.md, issue 21) on the frame of MODEL.md 6.2
# (cases/frame6/demo.yaml) under a suite of three synthetic motions (no
# downloaded data), checked by running the design.yaml it writes through
# `mhf suite` (an independent path: the suite runner's plans, statistics and
# drifts) on the same records:
#  - a linear drift design (storey heights from the suite's criteria): the
#    suite's median linear drift (largest storey) meets the target within
#    0.5 %, and design.json's achieved values are the suite's medians;
#  - a nonlinear drift design: the suite's median nonlinear drift within 0.5 %;
#  - a nonlinear y6 design: the median top displacement within 0.5 %;
#  - the median is the median: the achieved value lies between the
#    records' own values (the smallest and the largest differ);
#  - the design intensity: 1 when the suite lists it, else its first;
#  - bad inputs: a missing suite file, a record that cannot be found (the
#    suite's FILE:LINE:COL), storey heights that do not fit the case: exit 2,
#    one line, nothing written.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
PY=/usr/bin/python3
if ! $PY -c 'import numpy' 2>/dev/null; then echo "SKIP: $PY has no NumPy"; exit 77; fi
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
CASE="$SRC/cases/frame6/demo.yaml"
records='records:
  - {name: kt1, synthetic: {model: kanai-tajimi, pga: 250, duration: 8, dt: 0.01, seed: 11}}
  - {name: kt2, synthetic: {model: kanai-tajimi, pga: 300, duration: 8, dt: 0.01, seed: 12}}
  - {name: cp3, synthetic: {model: clough-penzien, pga: 280, duration: 8, dt: 0.01, seed: 13}}'
heights='criteria:
  storey_heights: [350, 350, 350, 350, 350, 350]'
printf '%s\n' "name: three" "case: $CASE" "$records" "intensities: [0.5, 1]" "$heights" >three.yaml
"$MHF" design "$CASE" --suite three.yaml --target drift=0.004 -o lin >lin.txt
"$MHF" design "$CASE" --suite three.yaml --target drift=0.004 --method nonlinear -o nl >nl.txt
"$MHF" design "$CASE" --suite three.yaml --target y6=4.0 --method nonlinear -o top >top.txt
for d in lin nl top; do
  printf '%s\n' "name: check" "case: $d/design.yaml" "$records" "intensities: [1]" "$heights" >check_$d.yaml
  "$MHF" suite check_$d.yaml -o suite_$d --jobs 2 >/dev/null 2>&1
done
# the design intensity without 1 in the suite: its first
printf '%s\n' "name: other" "case: $CASE" "$records" "intensities: [0.8, 2]" "$heights" >other.yaml
"$MHF" design "$CASE" --suite other.yaml --target drift=0.004 -o other >/dev/null
$PY - <<'PY'
import csv, json, sys
fails = 0
def check(ok, what):
    global fails
    fails += 0 if ok else 1
    print(("PASS: " if ok else "FAIL: ") + what)
def rel(a, b):
    return abs(a - b) / abs(b)
def median_of(d, method, key):
    return json.load(open(d + "/suite.json"))["statistics"][method]["1"][key]["median"]

for d, method, key, value in (("lin", "linear", "drift", 0.004), ("nl", "nonlinear", "drift", 0.004),
                              ("top", "nonlinear", "y6", 4.0)):
    dj = json.load(open(d + "/design.json"))
    check(dj["feasible"] and dj["suite"]["intensity"] == 1 and dj["suite"]["records"] == ["kt1", "kt2", "cp3"],
          "%s: feasible, at intensity 1 over the three records" % d)
    pick = (lambda v: max(v)) if key == "drift" else (lambda v: v[5])
    k2 = "drift" if key == "drift" else "displacement"
    got = {m: pick(median_of("suite_" + d, m, k2)) for m in ("linear", "nonlinear")}
    check(rel(got[method], value) <= 0.005,
          "%s: mhf suite on design.yaml: median %s %s %.7g meets %g within 0.5 %% (%.3f %%)"
          % (d, method, key, got[method], value, 100 * rel(got[method], value)))
    for m in ("linear", "nonlinear"):
        check(rel(dj["achieved"][m], got[m]) <= 0.005,
              "%s: design.json achieved.%s %.7g is the suite's median %.7g" % (d, m, dj["achieved"][m], got[m]))
    # the median, not a record's value: between the records' own
    rows = [r for r in csv.DictReader(open("suite_%s/suite.csv" % d)) if r["method"] == method]
    if key == "drift":
        per = sorted(max(float(r["drift%d" % i]) for i in range(1, 7)) for r in rows)
    else:
        per = sorted(float(r["y6"]) for r in rows)
    check(len(per) == 3 and per[0] <= dj["achieved"][method] * (1 + 5e-3) and dj["achieved"][method] <= per[2] * (1 + 5e-3)
          and per[0] < per[2], "%s: the records' own values %s bracket the median" % (d, per))
oj = json.load(open("other/design.json"))
check(oj["suite"]["intensity"] == 0.8, "a suite without intensity 1: the design is made at its first (0.8)")
lj, o2 = json.load(open("lin/design.json")), oj
check(o2["scale"] != lj["scale"], "another intensity, another design factor")
print("%d failed" % fails)
sys.exit(1 if fails else 0)
PY
# the suite's heights give way to --storey-heights
"$MHF" design "$CASE" --suite three.yaml --target drift=0.004 --storey-heights 700,700,700,700,700,700 -o tall >/dev/null
$PY -c "
import json, sys
a, b = json.load(open('lin/design.json')), json.load(open('tall/design.json'))
ok = b['scale'] < a['scale']
print(('PASS' if ok else 'FAIL') + ': --storey-heights overrides the suite criteria.storey_heights (taller storeys: a smaller factor)')
sys.exit(0 if ok else 1)"
# bad inputs
bad() { # expected-line-pattern what args...
  pat=$1; what=$2; shift 2
  set +e
  "$MHF" design "$CASE" "$@" -o out_bad >out.txt 2>err.txt
  rc=$?
  set -e
  if [ $rc -ne 2 ] || [ "$(wc -l <err.txt)" -ne 1 ] || ! grep -q "$pat" err.txt || [ -e out_bad ]; then
    echo "FAIL: $what: exit $rc, stderr:"; cat err.txt; exit 1
  fi
  echo "PASS: $what: $(cat err.txt)"
}
bad "^mhf: missing.yaml" "a missing suite file" --suite missing.yaml --target drift=0.004
printf '%s\n' "case: $CASE" "records:" "  - {name: a, synthetic: {pga: 200, duration: 5, dt: 0.01, seed: 1}}" \
  "  - {name: gone, record: not_there.txt, format: single, dt: 0.01}" >gone.yaml
bad "^mhf: gone.yaml:4:[0-9]*:.*not_there.txt" "a record that cannot be found" --suite gone.yaml --target y6=3
printf '%s\n' "case: $CASE" "$records" "criteria:" "  storey_heights: [350, 350]" >short.yaml
bad "^mhf: short.yaml:[0-9]*:[0-9]*:.*storey_heights" "storey heights that do not fit the case" --suite short.yaml --target drift=0.004
echo "all passed"
