#!/usr/bin/env bash
# Outputs (docs/robustness.md): written to temporary names and renamed when
# complete, so a finished run leaves no *.tmp.* file; an input is never
# overwritten: a case or a record that has the name of an output in the
# output folder is refused (exit 2) and left as it was.
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH"
fail=0
ok() { echo "PASS: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

case_text='structure: {mass: 1.0, stiffness: 39.478, damping: {modal: 0.05}}
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 10, L: [1.0]}'

# 1. a complete run: the outputs, no temporary file
mkdir -p run1
printf '%s\nexcitation:\n  synthetic: {pga: 100, duration: 2, dt: 0.01}\n' "$case_text" > run1/case.yaml
"$MHF" run run1/case.yaml -o run1/out >/dev/null 2>stderr || bad "run: $(cat stderr)"
[ -s run1/out/summary.json ] && [ -s run1/out/linear.csv ] && [ -s run1/out/nonlinear.csv ] \
  && ok "run: summary.json, linear.csv, nonlinear.csv" || bad "run: outputs missing: $(ls run1/out)"
[ -z "$(ls -A run1/out | grep '\.tmp\.')" ] && ok "run: no temporary file left" || bad "run: left $(ls run1/out)"

# 2. the case file is called summary.json in the output folder
mkdir -p run2
printf '%s\nexcitation:\n  synthetic: {pga: 100, duration: 2, dt: 0.01}\n' "$case_text" > run2/summary.json
sum=$(cksum < run2/summary.json)
"$MHF" run run2/summary.json -o run2 >/dev/null 2>stderr; rc=$?
[ $rc -eq 2 ] && grep -q "summary.json: refusing to overwrite an input file" stderr \
  && ok "a case named summary.json in the output folder: refused: $(cat stderr)" \
  || bad "case named summary.json: exit $rc: $(cat stderr)"
[ "$(cksum < run2/summary.json)" = "$sum" ] && ok "the case file is unchanged" || bad "the case file changed"
[ "$(ls -A run2)" = "summary.json" ] && ok "nothing else written" || bad "left: $(ls run2)"

# 3. the record is called linear.csv in the output folder (reached through a symlink)
mkdir -p run3/out
printf '0.0\n10.0\n-5.0\n3.0\n0.0\n' > run3/out/linear.csv
ln -s out/linear.csv run3/rec.txt
printf '%s\nexcitation:\n  ground: {record: rec.txt, dt: 0.01}\n' "$case_text" > run3/case.yaml
sum=$(cksum < run3/out/linear.csv)
"$MHF" run run3/case.yaml -o run3/out >/dev/null 2>stderr; rc=$?
[ $rc -eq 2 ] && grep -q "linear.csv: refusing to overwrite an input file" stderr \
  && ok "a record that is the output linear.csv: refused: $(cat stderr)" \
  || bad "record named linear.csv: exit $rc: $(cat stderr)"
[ "$(cksum < run3/out/linear.csv)" = "$sum" ] && ok "the record is unchanged" || bad "the record changed"
[ "$(ls -A run3/out)" = "linear.csv" ] && ok "nothing else written" || bad "left: $(ls run3/out)"
exit $fail
