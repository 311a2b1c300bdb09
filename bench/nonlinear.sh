#!/usr/bin/env bash
# bench/nonlinear.sh [--quick] - benchmarks of the nonlinear time-stepper,
# one `name,value,unit` line per figure on stdout (notes on stderr).
# Called by bench/run; runs alone as well.
#
#  - bench_nonlinear (bench/bench_nonlinear.c, against build-bench/libmhf.a):
#    the six-storey frame, Case III, El Centro, 60 s at dt = 0.001 s (CPU ms,
#    steps per second, error against dt / 10, energy balance), the same with
#    the automatic step, and the n = 200 shear buildings (an MHF damper in
#    every storey; in 7 storeys), full and reduced stepper;
#  - the SciPy peer (bench/peer_scipy.py, Debian's python3-scipy, installed
#    with apt-get when missing): the same frame with solve_ivp and a tanh
#    friction law, its time over mhf's and both errors against mhf at
#    dt / 10.
# Every figure is the median of >= 5 runs after a warm-up, with
# OPENBLAS_NUM_THREADS=1 (one core); `nonlinear_frame6_60s_ms_blas_env`
# (and `_wall_ms_blas_env`) repeat the frame's time with OpenBLAS threads
# as the environment has them: the process CPU time then includes the
# worker threads' spinning for ~0.1 s after OpenBLAS starts, which the
# wall time does not. OPENBLAS_CORETYPE is left alone. A failed
# self-check prints SELF-CHECK FAILED and makes the exit status 1.
# --quick: n = 200 over 1 s instead of 20 s, fewer frame repeats (7, not
# 15), the five SciPy repeats in processes side by side, one more than the
# cores; on the 2 GHz 2-core VM of bench/README.md 60-95 s wall, 55-88 s of
# it the SciPy peer (2.5 times one of its runs, 21-32 s there).
set -u
quick=""
for a in "$@"; do
  case "$a" in
  --quick) quick=--quick ;;
  -h | --help)
    sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//'
    exit 0
    ;;
  *)
    echo "bench/nonlinear.sh: unknown option '$a' (--quick)" >&2
    exit 2
    ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
bld="$root/build-bench" # the build of bench/run (same configuration)
records="${MHF_BENCH_RECORDS:-$root/../shared/data/records}"
py=/usr/bin/python3
fail=0

if ! "$py" -c 'import numpy, scipy' 2>/dev/null; then
  echo "bench/nonlinear.sh: installing python3-scipy (the SciPy peer)" >&2
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get install -y python3-scipy >&2 ||
    { echo "bench/nonlinear.sh: could not install python3-scipy" >&2; exit 1; }
fi
if [ ! -f "$bld/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$bld" -DCMAKE_BUILD_TYPE=Release -DMHF_BUILD_TESTS=OFF >/dev/null ||
    { echo "bench/nonlinear.sh: cmake failed" >&2; exit 1; }
fi
log=$(mktemp "${TMPDIR:-/tmp}/mhf-nonlinear.XXXXXX")
dump="$log.frame6.csv"
trap 'rm -f "$log" "$dump"' EXIT
make -C "$bld" -j"$(nproc)" mhf >/dev/null 2>"$log" || { cat "$log" >&2; exit 1; }
libs=$(pkg-config --libs fftw3 openblas libfyaml)
cc -O2 -std=c11 -D_XOPEN_SOURCE=700 -Wall -Wextra -I"$root/include" \
  "$root/bench/bench_nonlinear.c" "$bld/libmhf.a" $libs -lm -o "$bld/bench_nonlinear" ||
  { echo "bench/nonlinear.sh: building bench_nonlinear failed" >&2; exit 1; }

case3="$root/cases/frame6/case3.yaml"
OPENBLAS_NUM_THREADS=1 "$bld/bench_nonlinear" $quick --case "$case3" --records "$records" \
  --dump "$dump" || fail=1
"$bld/bench_nonlinear" $quick --only-frame6 --case "$case3" --records "$records" |
  sed -e 's/^nonlinear_frame6_60s_ms,/nonlinear_frame6_60s_ms_blas_env,/' \
    -e 's/^nonlinear_frame6_60s_wall_ms,/nonlinear_frame6_60s_wall_ms_blas_env,/' || fail=1
if [ -s "$dump" ]; then
  OPENBLAS_NUM_THREADS=1 "$py" "$root/bench/peer_scipy.py" $quick --records "$records" \
    --mhf "$dump" || fail=1
else
  echo "SELF-CHECK FAILED: no frame histories for the SciPy peer" >&2
  fail=1
fi
exit $fail
