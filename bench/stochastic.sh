#!/usr/bin/env bash
# bench/stochastic.sh [--quick] - benchmarks of `mhf rvt` (docs/stochastic.md),
# one `name,value,unit` line per figure on stdout (notes on stderr). Called
# by bench/run; runs alone as well (it builds build-bench/ when missing).
#
#  - rvt_frame6_ms: `mhf rvt cases/stochastic/frame6_kt.yaml` (Case III under
#    Kanai-Tajimi, every output, rvt.json and rvt.csv) as a whole process,
#    median of 15 after a warm-up; target <= 20 ms;
#  - rvt_check200_ms: the same with --check 200 (200 stationary motions, the
#    FFT response and the stepper each; --jobs 1), median of 5 (3 --quick);
#  - rvt_vs_montecarlo: rvt_check200_ms / rvt_frame6_ms, the speed-up RVT
#    gives over the Monte Carlo check of the same case.
# Self-checks: the quadrature converged, and the Monte Carlo linear rms of
# every output lies within 4 standard errors of the RVT rms (the same
# equivalent linear system); a failure prints SELF-CHECK FAILED, exit 1.
set -u
quick=0
for a in "$@"; do
  case "$a" in
  --quick) quick=1 ;;
  -h | --help)
    sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
    exit 0
    ;;
  *)
    echo "bench/stochastic.sh: unknown option '$a' (--quick)" >&2
    exit 2
    ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
bld="$root/build-bench"
py=/usr/bin/python3
fail=0
if [ ! -x "$bld/mhf" ] || [ ! -x "$bld/bench_linear" ]; then
  cmake -S "$root" -B "$bld" -DCMAKE_BUILD_TYPE=Release -DMHF_BUILD_TESTS=OFF >/dev/null &&
    make -C "$bld" -j2 mhf mhf_cli >/dev/null &&
    cc -O2 -std=c11 -D_XOPEN_SOURCE=700 -I"$root/include" -I"$root/src" "$root/bench/bench_linear.c" \
      "$bld/libmhf.a" $(pkg-config --libs fftw3 openblas libfyaml) -lm -o "$bld/bench_linear" ||
    { echo "bench/stochastic.sh: build failed" >&2; exit 1; }
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mhf-rvt.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
case_kt="$root/cases/stochastic/frame6_kt.yaml"
rvt=("$bld/mhf" rvt "$case_kt" -o "$tmp/rvt")
chk=("$bld/mhf" rvt "$case_kt" -o "$tmp/chk" --check 200 --jobs 1)
"${rvt[@]}" >/dev/null && "${chk[@]}" >/dev/null || { echo "bench/stochastic.sh: mhf rvt failed" >&2; exit 1; }
"$py" - "$tmp/chk/rvt.json" <<'PY' || { echo "SELF-CHECK FAILED: rvt vs its Monte Carlo check" >&2; fail=1; }
import json, sys
js = json.load(open(sys.argv[1])); c = js["check"]["linear"]; w = 0
for key, R in js["responses"].items():
    v = R["rms"] if isinstance(R["rms"], list) else [R["rms"]]
    m = c["rms_mean"][key] if isinstance(c["rms_mean"][key], list) else [c["rms_mean"][key]]
    s = c["rms_stderr"][key] if isinstance(c["rms_stderr"][key], list) else [c["rms_stderr"][key]]
    w = max(w, max(abs(a - b) / e for a, b, e in zip(m, v, s)))
print("# rvt_vs_montecarlo self-check: linear rms within %.2f standard errors" % w, file=sys.stderr)
sys.exit(0 if js["quadrature"]["converged"] and w <= 4 else 1)
PY
t_rvt=$("$bld/bench_linear" proc 15 -- "${rvt[@]}") || { echo "bench/stochastic.sh: timing failed" >&2; exit 1; }
reps=5
[ $quick = 1 ] && reps=3
t_chk=$("$bld/bench_linear" proc $reps -- "${chk[@]}") || { echo "bench/stochastic.sh: timing failed" >&2; exit 1; }
echo "rvt_frame6_ms,$t_rvt,ms"
echo "rvt_check200_ms,$t_chk,ms"
awk -v a="$t_chk" -v b="$t_rvt" 'BEGIN { printf "rvt_vs_montecarlo,%.4g,x\n", a / b }'
exit $fail
