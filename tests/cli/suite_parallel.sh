#!/usr/bin/env bash
# `mhf suite` in parallel (docs/suites.md): --jobs 2 and two shards joined by
# `mhf suite merge` give suite.csv and suite.json byte-identical to --jobs 1;
# merge refuses shards of other options, a missing shard and a shard given
# twice; --shard auto reads Slurm's array variables.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
pass() { echo "PASS: $*"; }
cat > p.yaml <<EOF2
name: par
case: $SRC/cases/frame6/case3.yaml
records:
  - {synthetic: {pga: 300, duration: 8, dt: 0.01, seed: 1}}
  - {synthetic: {pga: 200, duration: 12, dt: 0.01, seed: 2}}
  - {synthetic: {pga: 350, duration: 6, dt: 0.01, seed: 3}}
  - {synthetic: {pga: 250, duration: 10, dt: 0.02, seed: 4}}
  - {synthetic: {pga: 300, duration: 7, dt: 0.01, seed: 5, model: clough-penzien}}
intensities: [0.5, 1.25]
criteria: {storey_heights: [400, 400, 400, 400, 400, 400], gravity: 981}
EOF2
"$MHF" suite p.yaml -o j1 --jobs 1 >/dev/null
"$MHF" suite p.yaml -o j2 --jobs 2 >/dev/null
cmp -s j1/suite.csv j2/suite.csv && cmp -s j1/suite.json j2/suite.json && pass "--jobs 2 = --jobs 1, byte for byte" || fail "--jobs 2 differs"
"$MHF" suite p.yaml -o j3 --jobs 3 >/dev/null
cmp -s j1/suite.json j3/suite.json && pass "--jobs 3 = --jobs 1" || fail "--jobs 3 differs"
"$MHF" suite p.yaml -o s1 --shard 1/2 >/dev/null
SLURM_ARRAY_TASK_ID=8 SLURM_ARRAY_TASK_MIN=7 SLURM_ARRAY_TASK_COUNT=2 "$MHF" suite p.yaml -o s2 --shard auto >/dev/null
[ ! -e s1/suite.csv ] && [ -e s1/runs/suite.meta ] && pass "a shard writes runs/ only" || fail "shard outputs"
"$MHF" suite merge s2 s1 -o m >/dev/null
cmp -s j1/suite.csv m/suite.csv && cmp -s j1/suite.json m/suite.json && pass "two shards merged = unsharded, byte for byte" || fail "merged differs"
"$MHF" suite p.yaml -o t1 --shard 1/3 >/dev/null; "$MHF" suite p.yaml -o t2 --shard 2/3 >/dev/null
"$MHF" suite p.yaml -o t3 --shard 3/3 --jobs 2 >/dev/null
"$MHF" suite merge t1 t2 t3 -o m3 >/dev/null
cmp -s j1/suite.json m3/suite.json && pass "three shards merged = unsharded" || fail "three shards differ"
"$MHF" suite p.yaml -o o2 --shard 2/2 --method linear >/dev/null
set +e
"$MHF" suite merge s1 o2 -o x1 >/dev/null 2>e1; r1=$?
"$MHF" suite merge s1 -o x2 >/dev/null 2>e2; r2=$?
"$MHF" suite merge s1 s1 -o x3 >/dev/null 2>e3; r3=$?
"$MHF" suite merge s1 t2 t3 -o x4 >/dev/null 2>e4; r4=$?
env -u SLURM_ARRAY_TASK_ID "$MHF" suite p.yaml -o x5 --shard auto >/dev/null 2>e5; r5=$?
set -e
[ $r1 -eq 2 ] && grep -q 'different suite files or options' e1 && pass "merge: other options refused" || fail "merge other options: $r1 $(cat e1)"
[ $r2 -eq 2 ] && grep -q '1 shards given, the suite was split into 2' e2 && pass "merge: a missing shard refused" || fail "merge missing: $r2 $(cat e2)"
[ $r3 -eq 2 ] && grep -q 'are the same shard' e3 && pass "merge: a shard twice refused" || fail "merge twice: $r3 $(cat e3)"
[ $r4 -eq 2 ] && pass "merge: shards of different counts refused" || fail "merge counts: $r4 $(cat e4)"
[ $r5 -eq 2 ] && grep -q 'SLURM_ARRAY_TASK_ID' e5 && pass "--shard auto outside Slurm: exit 2" || fail "shard auto: $r5"
# coulomb dampers (the linear plan iterates on the amplitude, run after run
# on the same plan with --jobs 1): still --jobs 2 = --jobs 1, and the second
# record's runs are mhf run's for it, bit for bit
sed -e 's/law: mhf, mu: 0.2, gain: 490.5/law: coulomb, mu: 0.2, gain: 200/' "$SRC/cases/frame6/case3.yaml" |
  sed '/^excitation:/,$d' > coul.yaml
printf 'excitation:\n  synthetic: {pga: 300, duration: 4, dt: 0.01, seed: 2}\n' >> coul.yaml
cat > cs.yaml <<EOF2
case: coul.yaml
records:
  - {synthetic: {pga: 300, duration: 4, dt: 0.01, seed: 1}}
  - {synthetic: {pga: 300, duration: 4, dt: 0.01, seed: 2}}
  - {synthetic: {pga: 200, duration: 3, dt: 0.01, seed: 3}}
EOF2
"$MHF" suite cs.yaml -o c1 --jobs 1 >/dev/null 2>&1
"$MHF" suite cs.yaml -o c2 --jobs 2 >/dev/null 2>&1
cmp -s c1/suite.json c2/suite.json && pass "coulomb dampers: --jobs 2 = --jobs 1" || fail "coulomb: --jobs 2 differs"
"$MHF" run coul.yaml -o crun >/dev/null 2>&1
/usr/bin/python3 - <<'PY' && pass "coulomb dampers: a suite's run = mhf run's, bit for bit" || fail "coulomb: suite run differs from mhf run"
import json, sys
s = json.load(open("c1/suite.json")); r = json.load(open("crun/summary.json"))
u = {(x["record"], x["intensity"], x["method"]): x for x in s["runs"]}
sys.exit(0 if all(u[("synthetic-2", 1, m)]["peaks"][k] == r[m]["peaks"][k] for m in ("linear", "nonlinear")
                  for k in ("displacement", "absolute_acceleration", "damper_deformation", "damper_force")) else 1)
PY
[ $fails -eq 0 ] || { echo "$fails failures"; exit 1; }
