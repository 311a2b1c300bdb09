#!/usr/bin/env bash
# `mpirun -n 2 mhf suite` (docs/suites.md): the runs handed out dynamically
# to two ranks give suite.csv and suite.json byte-identical to the serial
# run, a failing run (a missing record) is an error row, not an abort, and
# ranks may run threads. Skipped (77) without mpirun or the MPI module.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
command -v mpirun >/dev/null || { echo "SKIP: no mpirun"; exit 77; }
[ -e "$(dirname "$MHF")/mhf_mpi.so" ] || { echo "SKIP: mhf built without MPI (MHF_MPI=OFF)"; exit 77; }
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
MPIRUN="mpirun --oversubscribe"
[ "$(id -u)" = 0 ] && MPIRUN="$MPIRUN --allow-run-as-root"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
pass() { echo "PASS: $*"; }
cat > m.yaml <<EOF2
name: mpi
case: $SRC/cases/frame6/case3.yaml
records:
  - {synthetic: {pga: 300, duration: 8, dt: 0.01, seed: 1}}
  - {synthetic: {pga: 200, duration: 12, dt: 0.01, seed: 2}}
  - {name: gone, record: no-such-record.txt, format: single, dt: 0.01}
  - {synthetic: {pga: 350, duration: 6, dt: 0.01, seed: 3}}
  - {synthetic: {pga: 250, duration: 10, dt: 0.02, seed: 4}}
intensities: [0.5, 1]
criteria: {storey_heights: [400, 400, 400, 400, 400, 400], gravity: 981}
EOF2
set +e
"$MHF" suite m.yaml -o serial --jobs 1 >serial.out 2>serial.err; rs=$?
timeout 120 $MPIRUN -n 2 "$MHF" suite m.yaml -o mpi2 >mpi2.out 2>mpi2.err; r2=$?
timeout 120 $MPIRUN -n 2 "$MHF" suite m.yaml -o mpi2j --jobs 2 >/dev/null 2>&1; r3=$?
set -e
[ $rs -eq 1 ] && pass "serial: the missing record's runs failed (exit 1)" || fail "serial exit $rs"
[ $r2 -ne 0 ] && [ $r2 -ne 124 ] && grep -q '^mhf: suite: 6 of 30 runs failed$' mpi2.err && pass "mpirun -n 2: error rows, the count, a non-zero exit ($r2), no hang" \
  || fail "mpirun -n 2: exit $r2; $(tail -3 mpi2.err)"
grep -c '^wrote mpi2$' mpi2.out | grep -qx 1 && pass "one rank writes" || fail "wrote lines: $(grep -c wrote mpi2.out)"
cmp -s serial/suite.csv mpi2/suite.csv && cmp -s serial/suite.json mpi2/suite.json && pass "mpirun -n 2 = serial, byte for byte" || fail "mpirun -n 2 differs"
cmp -s serial/suite.json mpi2j/suite.json && pass "mpirun -n 2 with 2 threads a rank = serial" || fail "mpirun -n 2 --jobs 2 differs ($r3)"
[ $fails -eq 0 ] || { echo "$fails failures"; exit 1; }
