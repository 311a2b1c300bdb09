#!/usr/bin/env bash
# cases/suites/frame6_records.yaml on the real records (../shared/data/records;
# skipped, 77, when that folder is absent): every run succeeds, and a suite's
# run of a record gives exactly the peaks `mhf run` gives for the case with
# that record and scale (the same computation, bit for bit); records are
# found through --records and MHF_RECORDS.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}" "${RECORDS:?}"
[ -d "$RECORDS" ] || { echo "SKIP: no records folder at $RECORDS"; exit 77; }
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
pass() { echo "PASS: $*"; }
"$MHF" suite "$SRC/cases/suites/frame6_records.yaml" --records "$RECORDS" -o rec --jobs 2 >rec.out
grep -q '^wrote rec$' rec.out && pass "the records suite runs (exit 0)" || fail "records suite"
# mhf run on the case with a record of the suite, at the suite's scale x intensity
mk_case() { # file, record line block
  sed '/^excitation:/,$d' "$SRC/cases/frame6/case3.yaml" > "$1"
  printf 'excitation:\n  ground:\n%s\n' "$2" >> "$1"
}
mk_case c_s00e_1.yaml "    {record: elcentro_1940_s00e_caltech_m_s2.txt, format: single, dt: 0.02, scale: 100.4}"
mk_case c_s00e_05.yaml "    {record: elcentro_1940_s00e_caltech_m_s2.txt, format: single, dt: 0.02, scale: 50.2}"
mk_case c_elc180_1.yaml "    {record: I-ELC180.AT2, scale: 1097}"
for c in c_s00e_1 c_s00e_05 c_elc180_1; do
  /usr/bin/python3 - "$c.yaml" <<'PY'
import sys
p = sys.argv[1]; s = open(p).read().replace("  ground:\n    {", "  ground: {")
open(p, "w").write(s)
PY
  "$MHF" run "$c.yaml" --records "$RECORDS" -o "run_$c" >/dev/null
done
/usr/bin/python3 - <<'PY' || fails=$((fails + 1))
import json, sys
s = json.load(open("rec/suite.json"))
runs = {(u["record"], u["intensity"], u["method"]): u for u in s["runs"]}
bad = 0
ok = all(u["status"] == "ok" for u in s["runs"]) and len(s["runs"]) == 30
print(("PASS" if ok else "FAIL") + ": 30 runs, all ok")
bad += not ok
for case, rec, x in (("c_s00e_1", "elcentro-s00e", 1), ("c_s00e_05", "elcentro-s00e", 0.5), ("c_elc180_1", "elcentro-180", 1)):
    r = json.load(open("run_%s/summary.json" % case))
    for meth in ("linear", "nonlinear"):
        u = runs[(rec, x, meth)]["peaks"]
        p = r[meth]["peaks"]
        same = all(u[k] == p[k] for k in ("displacement", "absolute_acceleration", "damper_deformation", "damper_force"))
        print(("PASS" if same else "FAIL") + ": %s@%g %s peaks = mhf run's, bit for bit" % (rec, x, meth))
        bad += not same
sys.exit(1 if bad else 0)
PY
cat > one.yaml <<EOF2
case: $SRC/cases/frame6/case3.yaml
records:
  - {record: ARL360.at2, scale: 1114}
EOF2
MHF_RECORDS="/nowhere:$RECORDS" "$MHF" suite one.yaml -o one --method linear >/dev/null && pass "records found through MHF_RECORDS" || fail "MHF_RECORDS"
[ $fails -eq 0 ] || { echo "$fails failures"; exit 1; }
