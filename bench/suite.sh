#!/usr/bin/env bash
# bench/suite.sh [--mhf BIN] [--scipy-ms MS] - the benchmarks of `mhf suite`
# (issue 20; bench/README.md), one `name,value,unit` line per figure:
#   suite_frame6_synth20_s   cases/suites/frame6_synthetic.yaml (20 records,
#                            baseline, linear, nonlinear: 60 runs), --jobs 1,
#                            the whole process (median of 5 after a warm-up)
#   suite_jobs2_speedup      the same with --jobs 1 over --jobs 2
#   suite_mpi2_speedup       mpirun -n 1 over mpirun -n 2 (the synthetic suite at
#                            four intensities, 240 runs, to amortise MPI's
#                            start-up; skipped without mpirun or the MPI module)
#   suite_vs_peers           per run: the NumPy linear peer (bench/peer_numpy.py,
#                            whole process) on two of the real records (the
#                            single-column ones the peer reads) against
#                            mhf's linear per-run time in a suite of them (at
#                            eight intensities: 16 runs, the whole process
#                            over 16), and
#                            (with --scipy-ms: the SciPy peer's 60 s El Centro run
#                            of bench/nonlinear.sh) the SciPy nonlinear peer
#                            against mhf's nonlinear per-run time; the smaller
# Self-checks: every run ok, --jobs 2 and mpirun -n 2 byte-identical to
# --jobs 1, the peer's linear displacements within 1e-6 of mhf's; a failed
# check prints SELF-CHECK FAILED and makes the exit status 1.
set -u -o pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mhf="$root/build-bench/mhf" scipy_ms=""
while [ $# -gt 0 ]; do
  case "$1" in
  --mhf) mhf=$2; shift ;;
  --scipy-ms) scipy_ms=$2; shift ;;
  *) echo "bench/suite.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$mhf" ] || { echo "bench/suite.sh: no mhf at $mhf (build it or give --mhf)" >&2; exit 2; }
py=/usr/bin/python3
records="${MHF_BENCH_RECORDS:-$root/../shared/data/records}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mhf-bench-suite.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
synth="$root/cases/suites/frame6_synthetic.yaml"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
median_s() { # command...: the median wall time of 5 runs after a warm-up, seconds
  "$@" >/dev/null 2>&1
  for k in 1 2 3 4 5; do
    local t0 t1
    t0=$(date +%s%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s%N)
    echo $(((t1 - t0) / 1000))
  done | sort -n | sed -n 3p | awk '{ printf "%.4f\n", $1 / 1e6 }'
}
check_ok() { # dir runs
  local n
  n=$(awk -F, 'NR > 1 && $4 == "ok"' "$1/suite.csv" | wc -l)
  [ "$n" = "$2" ] || { echo "SELF-CHECK FAILED: $1: $n of $2 runs ok" >&2; fail=1; }
}

# ---- the synthetic suite, --jobs 1 and 2 ----
t1=$(median_s "$mhf" suite "$synth" -o "$tmp/j1" --jobs 1)
check_ok "$tmp/j1" 60
echo "suite_frame6_synth20_s,$t1,s"
t2=$(median_s "$mhf" suite "$synth" -o "$tmp/j2" --jobs 2)
cmp -s "$tmp/j1/suite.json" "$tmp/j2/suite.json" || { echo "SELF-CHECK FAILED: --jobs 2 differs" >&2; fail=1; }
echo "suite_frame6_synth20_jobs2_s,$t2,s"
awk -v a="$t1" -v b="$t2" 'BEGIN { printf "suite_jobs2_speedup,%.4g,x\n", a / b }'

# ---- MPI ----
if command -v mpirun >/dev/null && [ -e "$(dirname "$mhf")/mhf_mpi.so" ]; then
  sed -e 's/^name: .*/name: frame6-synthetic-x4/' "$synth" > "$tmp/synth4.yaml"
  echo "intensities: [0.5, 1, 1.5, 2]" >> "$tmp/synth4.yaml"
  sed -i "s|^case: .*|case: $root/cases/frame6/case3.yaml|" "$tmp/synth4.yaml"
  mr="mpirun --oversubscribe"
  [ "$(id -u)" = 0 ] && mr="$mr --allow-run-as-root"
  m1=$(median_s $mr -n 1 "$mhf" suite "$tmp/synth4.yaml" -o "$tmp/m1")
  m2=$(median_s $mr -n 2 "$mhf" suite "$tmp/synth4.yaml" -o "$tmp/m2")
  check_ok "$tmp/m1" 240
  cmp -s "$tmp/m1/suite.json" "$tmp/m2/suite.json" || { echo "SELF-CHECK FAILED: mpirun -n 2 differs" >&2; fail=1; }
  echo "suite_mpi1_synth80_s,$m1,s"
  echo "suite_mpi2_synth80_s,$m2,s"
  awk -v a="$m1" -v b="$m2" 'BEGIN { printf "suite_mpi2_speedup,%.4g,x\n", a / b }'
else
  echo "# suite_mpi2_speedup: skipped (no mpirun or no MPI module)" >&2
fi

# ---- per run against the peers (real records) ----
if [ -d "$records" ] && "$py" -c 'import numpy, yaml' 2>/dev/null; then
  cat > "$tmp/peers.yaml" <<EOF2
name: peers
case: $root/cases/frame6/case3.yaml
records:
  - {name: s00e, record: elcentro_1940_s00e_caltech_m_s2.txt, format: single, dt: 0.02, scale: 100}
  - {name: chopra, record: elcentro_1940_ns_chopra_notebooks.dat, format: single, dt: 0.02, scale: 980.665}
intensities: [0.25, 0.5, 0.75, 1, 1.25, 1.5, 1.75, 2]
baseline: none
EOF2
  tl=$(median_s "$mhf" suite "$tmp/peers.yaml" --records "$records" -o "$tmp/pl" --method linear)
  check_ok "$tmp/pl" 16
  sed 's/^baseline: none/baseline: none\nduration: 60/' "$tmp/peers.yaml" > "$tmp/peers60.yaml"
  tn=$(median_s "$mhf" suite "$tmp/peers60.yaml" --records "$records" -o "$tmp/pn" --method nonlinear)
  check_ok "$tmp/pn" 16
  mhf_lin_ms=$(awk -v t="$tl" 'BEGIN { printf "%.4f", 1e3 * t / 16 }')
  mhf_nl_ms=$(awk -v t="$tn" 'BEGIN { printf "%.4f", 1e3 * t / 16 }')
  echo "suite_linear_per_run_ms,$mhf_lin_ms,ms"
  echo "suite_nonlinear_60s_per_run_ms,$mhf_nl_ms,ms"
  # the NumPy peer on each record: its case, mhf's FFT length and duration
  sum=0
  for spec in "s00e|elcentro_1940_s00e_caltech_m_s2.txt|format: single, dt: 0.02, scale: 100" \
    "chopra|elcentro_1940_ns_chopra_notebooks.dat|format: single, dt: 0.02, scale: 980.665"; do
    IFS='|' read -r name file opts <<<"$spec"
    sed '/^excitation:/,$d' "$root/cases/frame6/case3.yaml" > "$tmp/$name.yaml"
    echo "excitation: {ground: {record: $file, $opts}}" >> "$tmp/$name.yaml"
    "$mhf" run "$tmp/$name.yaml" --records "$records" --method linear -o "$tmp/run_$name" >/dev/null ||
      { echo "SELF-CHECK FAILED: mhf run $name" >&2; fail=1; continue; }
    read -r nfft dur < <("$py" -c 'import json, sys
s = json.load(open(sys.argv[1])); print(s["linear"]["nfft"], repr(s["duration"]))' "$tmp/run_$name/summary.json")
    tp=$(median_s "$py" "$root/bench/peer_numpy.py" "$tmp/$name.yaml" --records "$records" --nfft "$nfft" \
      --duration "$dur" --out "$tmp/peer_$name.csv")
    err=$("$py" "$root/bench/peer_numpy.py" "$tmp/$name.yaml" --records "$records" --nfft "$nfft" \
      --duration "$dur" --out "$tmp/peer_$name.csv" --check "$tmp/run_$name/linear.csv" | awk -F, '/^peer_vs_mhf_rel,/ { print $2 }' | tail -1)
    awk -v e="${err:-1}" 'BEGIN { exit !(e + 0 <= 1e-6) }' ||
      { echo "SELF-CHECK FAILED: NumPy peer on $name: $err" >&2; fail=1; }
    sum=$(awk -v a="$sum" -v b="$tp" 'BEGIN { print a + b }')
  done
  peer_ms=$(awk -v s="$sum" 'BEGIN { printf "%.4f", 1e3 * s / 2 }')
  echo "suite_peer_numpy_per_run_ms,$peer_ms,ms"
  rn=$(awk -v a="$peer_ms" -v b="$mhf_lin_ms" 'BEGIN { printf "%.4g", a / b }')
  echo "suite_vs_numpy,$rn,x"
  best=$rn
  if [ -n "$scipy_ms" ]; then
    rs=$(awk -v a="$scipy_ms" -v b="$mhf_nl_ms" 'BEGIN { printf "%.4g", a / b }')
    echo "suite_vs_scipy,$rs,x"
    best=$(awk -v a="$rn" -v b="$rs" 'BEGIN { print (a < b ? a : b) }')
  else
    echo "# suite_vs_peers: the NumPy peer only (no SciPy figure: --scipy-ms)" >&2
  fi
  echo "suite_vs_peers,$best,x"
else
  echo "# suite_vs_peers: skipped (no records folder or no NumPy/PyYAML)" >&2
fi
exit $fail
