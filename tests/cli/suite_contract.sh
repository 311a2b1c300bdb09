#!/usr/bin/env bash
# `mhf suite` (issue 20, docs/suites.md): the contract of suite.csv and
# suite.json on a small synthetic suite; bad suite files are exit 2 with
# FILE:LINE:COL before anything runs; a missing and a malformed record in
# the middle of a suite are error rows (the others go on), one stderr line
# a failed run, the count, exit 1; a folder of another suite is refused.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
"$MHF" suite --help | grep -q 'usage: mhf suite'
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
pass() { echo "PASS: $*"; }

# ---- bad suite files: exit 2, FILE:LINE:COL, nothing written ----
bad() { # name, expected FILE:LINE:COL prefix, text
  printf '%s' "$3" > "$1.yaml"
  set +e; "$MHF" suite "$1.yaml" -o "out_$1" >/dev/null 2>err_$1; rc=$?; set -e
  if [ $rc -eq 2 ] && grep -q "^mhf: $2" "err_$1" && [ ! -e "out_$1/suite.csv" ]; then
    pass "bad suite $1: exit 2 at $2"
  else fail "bad suite $1: rc $rc, stderr: $(cat err_$1)"; fi
}
C="$SRC/cases/frame6/case3.yaml"
bad unknown_key "unknown_key.yaml:3:1: unknown key 'recrods'" "case: $C
records: [{synthetic: {seed: 1}}]
recrods: 1
"
bad no_records "no_records.yaml:1:1: .*'records'" "case: $C
"
bad entry_key "entry_key.yaml:3:31: unknown key 'scal'" "case: $C
records:
  - {record: a.txt, dt: 0.01, scal: 2}
"
bad both "both.yaml:3:6: .*exactly one of 'record' or 'synthetic'" "case: $C
records:
  - {record: a.txt, synthetic: {seed: 1}}
"
bad dup_name "dup_name.yaml:4:6: record name 'synthetic-1' is used twice" "case: $C
records:
  - {synthetic: {seed: 1}}
  - {synthetic: {seed: 1, pga: 100}}
"
bad bad_name "bad_name.yaml:3:12: record name 'a/b'" "case: $C
records:
  - {name: a/b, synthetic: {seed: 1}}
"
bad intensity "intensity.yaml:3:18: intensities must be > 0" "case: $C
records: [{synthetic: {seed: 1}}]
intensities: [1, -2]
"
bad heights "heights.yaml:5:20: criteria.storey_heights has 2 values but the case has 6" "case: $C
records: [{synthetic: {seed: 1}}]
criteria:
  gravity: 981
  storey_heights: [400, 400]
"
bad yaml "yaml.yaml:[0-9]*:[0-9]*: YAML syntax error" "case: $C
records: [{synthetic: {seed: 1}
"
bad format "format.yaml:3:29: unknown record format 'singel'" "case: $C
records:
  - {record: a.txt, format: singel}
"
bad case_missing "case_missing.yaml:1:7: case nowhere.yaml: cannot open" "case: nowhere.yaml
records: [{synthetic: {seed: 1}}]
"
printf 'name,record,scal\nx,a.txt,1\n' > recs.csv
bad csv_column "recs.csv:1:13: unknown column 'scal'" "case: $C
records: recs.csv
"
printf 'name,record,dt\nx,a.txt,0.01\ny,b.txt,fast\n' > recs2.csv
bad csv_value "recs2.csv:3:9: records: dt must be a finite number" "case: $C
records: recs2.csv
"
# found by fuzz_suite: the case reader's text checks and limits apply (libfyaml
# looped forever on these bytes after a '%' directive; aliases, a second document)
bad directive_utf8 "directive_utf8.yaml:2:2: the suite file is not UTF-8 text (byte 0xd5)" "$(printf '\n%%\325\347\375\177')"
bad alias "alias.yaml:2:11: YAML aliases (\*name) are not supported in suite files" "case: &a $C
records: *a
"
bad two_documents "two_documents.yaml:3:1: the suite file holds more than one YAML document" "case: $C
records: [{synthetic: {seed: 1}}]
---
"
# a NUL byte in the records CSV ended its field silently ("b" was read)
printf 'record\na.txt\nb\0.txt\n' > nul.csv
bad csv_nul "nul.csv:3:2: the records CSV contains a NUL byte" "case: $C
records: nul.csv
"
# record names were compared pairwise: 100000 CSV records took 40 s to read
# (100000: the most a suite may have)
/usr/bin/python3 -c "
with open('many.csv', 'w') as f:
    f.write('record\n' + ''.join('r%d.txt\n' % k for k in range(99999)) + 'r7.txt\n')"
t0=$(date +%s)
bad many_records "many.csv:100001:1: record name 'r7' is used twice (also at line 9)" "case: $C
records: many.csv
"
[ $(($(date +%s) - t0)) -lt 20 ] && pass "100000 CSV records checked in $(($(date +%s) - t0)) s" || fail "100000 CSV records took $(($(date +%s) - t0)) s"
set +e; "$MHF" suite 2>/dev/null; rc=$?; "$MHF" suite x.yaml --jobs 0 2>/dev/null; rc2=$?
"$MHF" suite x.yaml --shard 3/2 2>/dev/null; rc3=$?; set -e
[ $rc -eq 2 ] && [ $rc2 -eq 2 ] && [ $rc3 -eq 2 ] && pass "usage errors exit 2" || fail "usage errors: $rc $rc2 $rc3"

# ---- a suite with a missing and a malformed record in the middle ----
/usr/bin/python3 - <<'PY'
import math
with open("good.txt", "w") as f:
    for k in range(800):
        t = 0.01 * k
        f.write("%.6f\n" % (200 * math.sin(2 * math.pi * 1.1 * t) * math.exp(-0.3 * t) * min(1, t)))
with open("broken.txt", "w") as f:
    f.write("0.1\n0.2\n0.3\nnot-a-number\n0.5\n")
PY
cat > mixed.yaml <<EOF2
name: mixed
case: $C
records:
  - {name: first, record: good.txt, format: single, dt: 0.01}
  - {name: missing, record: no-such-record.txt, format: single, dt: 0.01}
  - {name: broken, record: broken.txt, format: single, dt: 0.01}
  - {synthetic: {pga: 250, duration: 8, dt: 0.01, seed: 3}}
intensities: [0.5, 1]
duration: 15
criteria:
  storey_heights: [400, 400, 400, 400, 400, 400]
  gravity: 981
EOF2
set +e; "$MHF" suite mixed.yaml -o mixed --jobs 2 >mixed.out 2>mixed.err; rc=$?; set -e
[ $rc -eq 1 ] && pass "failed runs: exit 1" || fail "failed runs: exit $rc"
grep -q '^mhf: suite: 12 of 24 runs failed$' mixed.err && pass "the count line" || fail "count line: $(tail -1 mixed.err)"
[ "$(grep -c '^mhf: missing@' mixed.err)" = 6 ] && grep -q "^mhf: missing@1 linear: mixed.yaml:5:6: record missing: record 'no-such-record.txt' not found" mixed.err \
  && pass "missing record: 6 lines with FILE:LINE:COL" || fail "missing record lines: $(grep missing@ mixed.err | head -2)"
grep -q "^mhf: broken@0.5 nonlinear: \(\./\)\?broken.txt:4:1: " mixed.err && pass "malformed record: the record's FILE:LINE:COL" \
  || fail "malformed record line: $(grep broken@ mixed.err | head -1)"
[ "$(tail -1 mixed.err)" = "mhf: suite: 12 of 24 runs failed" ] && pass "the count is the last line" || fail "last line"
/usr/bin/python3 - mixed <<'PY' || fails=$((fails + 1))
import csv, json, sys, math
d = sys.argv[1]
rows = list(csv.reader(open(d + "/suite.csv")))
head = rows[0]
dampers = ["s%d%s" % (k, x) for k in range(1, 7) for x in "ab"]
want = (["record", "intensity", "method", "status"] + ["y%d" % i for i in range(1, 7)] +
        ["a%d" % i for i in range(1, 7)] + ["d_" + n for n in dampers] + ["f_" + n for n in dampers] +
        ["base_shear"] + ["drift%d" % i for i in range(1, 7)])
bad = 0
def check(what, cond):
    global bad
    print(("PASS: " if cond else "FAIL: ") + what)
    bad += 0 if cond else 1
check("suite.csv columns exactly", head == want)
body = rows[1:]
check("24 rows in record, intensity, method order",
      [(r[0], r[1], r[2]) for r in body] ==
      [(n, x, m) for n in ("first", "missing", "broken", "synthetic-3") for x in ("0.5", "1")
       for m in ("baseline", "linear", "nonlinear")])
err = [r for r in body if r[3] == "error"]
check("error rows: missing and broken, peaks empty",
      sorted({r[0] for r in err}) == ["broken", "missing"] and all(all(v == "" for v in r[4:]) for r in err))
ok = [r for r in body if r[3] == "ok"]
check("ok rows: every value a finite number", all(all(math.isfinite(float(v)) for v in r[4:]) for r in ok))
s = json.load(open(d + "/suite.json"))
check("suite.json keys", list(s) == ["suite", "case", "n", "dampers", "units", "methods", "intensities",
                                     "runs", "statistics", "accuracy", "criteria", "failed", "warnings"])
check("suite.json header", s["suite"] == "mixed" and s["case"] == "frame6-case3" and s["n"] == 6
      and s["dampers"] == dampers and s["units"] == {"force": "kN", "length": "cm", "time": "s"}
      and s["methods"] == ["baseline", "linear", "nonlinear"] and s["intensities"] == [0.5, 1])
check("24 runs, 12 failed", len(s["runs"]) == 24 and len(s["failed"]) == 12
      and all(f["record"] in ("missing", "broken") and f["error"] for f in s["failed"]))
keys = ["displacement", "absolute_acceleration", "damper_deformation", "damper_force", "base_shear", "drift"]
r0 = s["runs"][1]
check("a run's keys", list(r0) == ["record", "intensity", "method", "status", "peaks", "rms"]
      and list(r0["peaks"]) == keys and list(r0["rms"]) == keys)
e0 = [r for r in s["runs"] if r["status"] == "error"][0]
check("an error run has its error", "error" in e0 and e0["error"])
# the json's peaks are the csv's numbers, bit for bit
for r, row in zip(s["runs"], body):
    if r["status"] != "ok":
        continue
    vals = r["peaks"]["displacement"] + r["peaks"]["absolute_acceleration"] + r["peaks"]["damper_deformation"] + \
        r["peaks"]["damper_force"] + [r["peaks"]["base_shear"]] + r["peaks"]["drift"]
    if vals != [float(v) for v in row[4:]]:
        check("json peaks = csv peaks for %s %s" % (r["record"], r["method"]), False)
        break
else:
    check("json peaks = csv peaks", True)
check("statistics per method and intensity key", list(s["statistics"]) == ["baseline", "linear", "nonlinear"]
      and list(s["statistics"]["linear"]) == ["0.5", "1"]
      and list(s["statistics"]["linear"]["1"]) == keys
      and list(s["statistics"]["linear"]["1"]["displacement"]) == ["count", "median", "log_std", "mean", "min", "max"]
      and s["statistics"]["linear"]["1"]["displacement"]["count"] == 2)
check("accuracy per intensity", list(s["accuracy"]) == ["0.5", "1"] and
      list(s["accuracy"]["1"]["displacement"]) == ["ratio_median", "ratio_min", "ratio_max"])
check("criteria of the case's methods", list(s["criteria"]) == ["linear", "nonlinear"] and
      list(s["criteria"]["linear"]) == ["J1", "J2", "J3", "J4", "J5", "J6", "J11", "J12", "per_run"]
      and len(s["criteria"]["linear"]["per_run"]) == 4)
sys.exit(1 if bad else 0)
PY
# the pictures, redrawn by mhf plot DIR
"$MHF" plot mixed >/dev/null 2>&1 || true
ok=1; for f in profile_displacement profile_absolute_acceleration profile_drift accuracy criteria; do
  for e in png svg; do [ -s "mixed/$f.$e" ] || ok=0; done; done
[ $ok = 1 ] && pass "mhf plot DIR draws the suite's pictures (PNG and SVG)" || fail "suite pictures: $(ls mixed)"
# an output over an input: refused
mkdir -p ow && printf 'record\n../good.txt\n' > ow/suite.csv && printf 'case: %s\nrecords: suite.csv\n' "$C" > ow/s.yaml
set +e; "$MHF" suite ow/s.yaml -o ow >/dev/null 2>ow.err; rc=$?; set -e
[ $rc -eq 2 ] && grep -q 'refusing to overwrite an input' ow.err && [ "$(head -1 ow/suite.csv)" = record ] \
  && pass "an output over an input (the records CSV) is refused" || fail "overwrite: rc $rc $(cat ow.err)"
# folder of another suite: refused
sed 's/^name: mixed/name: other/' mixed.yaml > other.yaml
set +e; "$MHF" suite other.yaml -o mixed >/dev/null 2>other.err; rc=$?; set -e
[ $rc -eq 2 ] && grep -q "holds the runs of another suite ('mixed')" other.err && pass "another suite's folder is refused" \
  || fail "another suite's folder: rc $rc $(cat other.err)"
# baseline none: only J11, warned
sed -e 's/^name: mixed/name: nobase/' -e 's/^duration: 15/duration: 15\nbaseline: none/' mixed.yaml | grep -v 'missing\|broken' > nobase.yaml
"$MHF" suite nobase.yaml -o nobase --method linear >/dev/null
/usr/bin/python3 -c "
import json,sys; s=json.load(open('nobase/suite.json'))
ok = s['methods']==['linear'] and list(s['criteria']['linear'])==['J11','per_run'] and any('baseline: none' in w for w in s['warnings'])
print(('PASS' if ok else 'FAIL')+': baseline none: J11 only, with a warning'); sys.exit(0 if ok else 1)" || fails=$((fails + 1))
# a baseline case, records from a CSV file, --histories
printf 'name,record,format,dt\nfirst,good.txt,single,0.01\nsecond,good.txt,,0.01\n' > recs_ok.csv
cat > based.yaml <<EOF2
case: $C
records: recs_ok.csv
baseline: $SRC/cases/frame6/case2.yaml
duration: 10
EOF2
"$MHF" suite based.yaml -o based --histories >/dev/null
"$MHF" run "$SRC/cases/frame6/demo.yaml" -o demo --method linear >/dev/null
/usr/bin/python3 - <<'PY' || fails=$((fails + 1))
import csv, json, sys
s = json.load(open("based/suite.json"))
ok = (s["methods"] == ["baseline_linear", "baseline_nonlinear", "linear", "nonlinear"]
      and [r["record"] for r in s["runs"]][::4] == ["first", "second"]
      and all(r["status"] == "ok" for r in s["runs"]))
print(("PASS" if ok else "FAIL") + ": a baseline case runs with the case's methods; records from a CSV")
hd = next(csv.reader(open("based/runs/first@1/nonlinear.csv")))
ref = next(csv.reader(open("demo/linear.csv")))
rows = list(csv.reader(open("based/runs/first@1/baseline_linear.csv")))
ok2 = hd == ref and len(rows) > 900
print(("PASS" if ok2 else "FAIL") + ": --histories writes each run's history with mhf run's columns")
r = {(u["record"], u["method"]): u for u in s["runs"]}
ok3 = all(r[("first", m)]["peaks"] == r[("second", m)]["peaks"] for m in s["methods"])
print(("PASS" if ok3 else "FAIL") + ": the same record under two names gives the same peaks")
sys.exit(0 if ok and ok2 and ok3 else 1)
PY
[ $fails -eq 0 ] || { echo "$fails failures"; exit 1; }
