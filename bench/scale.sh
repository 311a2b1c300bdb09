#!/usr/bin/env bash
# bench/scale.sh [--quick] - the stepper at scale (issue 23): `mhf run
# --method nonlinear` as a whole process on the shear chains of
# cases/scale/ (bench/gen_chain.py), one `name,value,unit` line per figure
# on stdout, notes on stderr. Called by bench/run; runs alone as well.
#
#  - stepper_chain200_s: chain_200.yaml (a coulomb device on a brace in
#    every storey, 2 % mass-proportional damping, 53.76 s of El Centro at
#    dt = 0.001 s), seconds. Target <= 1.3.
#  - stepper_chain_scaling: time(chain_1000) / time(chain_200). Target
#    <= 6 (linear cost in the model size).
#  - stepper_chain200_mhf_modal_s: chain200_mhf_modal.yaml (an MHF damper
#    on a brace in every storey, 2 % modal damping), seconds. Target <= 3.
#  - stepper_chain200_2s_dense_s, _sparse_s, _dense_over_sparse: the first
#    2 s of chain_200 with `analysis.stepper: dense` and `sparse`, run
#    alternately (the earlier stepper side by side with the sparse path;
#    their roof peaks must agree to 1e-9).
#
# Each figure is the median of 5 runs (--quick: 1) after a warm-up, on the
# build of bench/run (build-bench, Release) with OPENBLAS_NUM_THREADS as
# the environment has it. Before the full runs, a probe over the first
# 0.5 s of the record predicts the whole run: a run predicted above ten
# times its target is made once (no repeats), and when chain_200 is
# predicted above 13 s (the dense stepper: chain_1000 would take hours)
# the scaling is measured on runs of both chains over the first 0.1 s
# instead (unit `x_from_0.1s_runs`; the fixed costs of reading and
# setting up weigh more there). --quick skips a figure predicted above ten
# times its target, and the scaling when chain_200 is over 13 s (value
# nan, a note says so).
# Every run's peak roof displacement must be finite and the chain_200 one
# within 1 % of the 41.47 cm issue 23 and OpenSees give, or it prints
# SELF-CHECK FAILED and the exit status is 1.
set -u
quick=0
for a in "$@"; do
  case "$a" in
  --quick) quick=1 ;;
  -h | --help)
    sed -n '2,/^set -u/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
    exit 0
    ;;
  *)
    echo "bench/scale.sh: unknown option '$a' (--quick)" >&2
    exit 2
    ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
bld="${MHF_BENCH_BUILD:-$root/build-bench}" # the build of bench/run (Release)
records="${MHF_BENCH_RECORDS:-$root/../shared/data/records}"
cases="$root/cases/scale"
py=/usr/bin/python3
fail=0
if [ ! -d "$records" ]; then
  echo "bench/scale.sh: $records is missing: skipping the chains" >&2
  exit 0
fi
if [ ! -f "$bld/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$bld" -DCMAKE_BUILD_TYPE=Release -DMHF_BUILD_TESTS=OFF >/dev/null ||
    { echo "bench/scale.sh: cmake failed" >&2; exit 1; }
fi
make -C "$bld" -j"$(nproc)" mhf_cli >/dev/null 2>&1 || { echo "bench/scale.sh: build failed" >&2; exit 1; }
mhf="$bld/mhf"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mhf-scale.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
for c in chain_200 chain_1000 chain200_mhf_modal; do
  [ -f "$cases/$c.yaml" ] || { echo "bench/scale.sh: $cases/$c.yaml is missing (bench/gen_chain.py)" >&2; exit 1; }
  # the probes: the same case over the first 0.5 s, and 0.1 s
  sed 's/^  duration: 53.76$/  duration: 0.5/' "$cases/$c.yaml" >"$tmp/${c}_probe.yaml"
  sed 's/^  duration: 53.76$/  duration: 0.1/' "$cases/$c.yaml" >"$tmp/${c}_short.yaml"
  sed -e 's/^  duration: 53.76$/  duration: 2/' "$cases/$c.yaml" >"$tmp/${c}_2s.yaml"
  grep -q '^  duration: 0.5$' "$tmp/${c}_probe.yaml" ||
    { echo "bench/scale.sh: $c.yaml has no 'duration: 53.76' line to shorten" >&2; exit 1; }
done

# (once runs in command substitutions: a failure leaves $tmp/failed)
once() { # CASE_FILE -> wall seconds of one whole process on stdout; checks the roof peak
  local out="$tmp/out" t0 t1
  rm -rf "$out"
  t0=$(date +%s%N)
  "$mhf" run "$1" --records "$records" --method nonlinear -o "$out" >/dev/null 2>"$tmp/err" ||
    { echo "SELF-CHECK FAILED: mhf run $1: $(head -n 3 "$tmp/err")" >&2; : >"$tmp/failed"; echo nan; return; }
  t1=$(date +%s%N)
  "$py" -c 'import json, math, sys
p = json.load(open(sys.argv[1]))["nonlinear"]["peaks"]["displacement"][-1]
sys.exit(0 if math.isfinite(p) else 1)' "$out/summary.json" ||
    { echo "SELF-CHECK FAILED: $1: the roof peak is not finite" >&2; : >"$tmp/failed"; }
  cp "$out/summary.json" "$tmp/last_summary.json"
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f\n", (b - a) / 1e9 }'
}
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else print v[int((NR + 1) / 2)] }'; }
timed() { # CASE_FILE REPEATS -> the median of REPEATS runs after a warm-up
  local k
  once "$1" >/dev/null
  for ((k = 0; k < $2; k++)); do once "$1"; done | median
}
predict() { # CASE -> the whole run predicted from the 0.5-s probe (s)
  local p
  p=$(once "$tmp/${1}_probe.yaml")
  awk -v p="$p" 'BEGIN { printf "%.4g\n", p * 53.76 / 0.5 }'
}
over() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a > b) }'; }

reps=5
[ $quick = 1 ] && reps=1
figure() { # NAME CASE TARGET -> prints NAME,VALUE,s and leaves the value in $last
  local name=$1 c=$2 target=$3 pred n=$reps
  pred=$(predict "$c")
  if over "$pred" "$(awk -v t="$target" 'BEGIN { print 10 * t }')"; then
    if [ $quick = 1 ]; then
      echo "# $name: skipped in --quick: predicted $pred s from a 0.5-s probe (target <= $target s)" >&2
      echo "$name,nan,s"
      last=nan
      return
    fi
    n=0 # one run, no warm-up
  fi
  if [ $n = 0 ]; then last=$(once "$cases/$c.yaml"); else last=$(timed "$cases/$c.yaml" $n); fi
  echo "$name,$last,s"
  local met=missed
  awk -v a="$last" -v t="$target" 'BEGIN { exit !(a <= t) }' && met=met
  echo "# $name: $last s (predicted $pred s), target <= $target s: $met" >&2
}

figure stepper_chain200_s chain_200 1.3
t200=$last
if [ "$t200" != nan ]; then
  "$py" -c 'import json, sys
s = json.load(open(sys.argv[1]))["nonlinear"]
p = s["peaks"]["displacement"][-1]
sys.exit(0 if abs(p - 41.47) <= 0.01 * 41.47 and s["path"] == "sparse" else 1)' \
    "$tmp/last_summary.json" ||
    { echo "SELF-CHECK FAILED: chain_200: the roof peak is not 41.47 cm within 1 %, or not the sparse path" >&2; fail=1; }
fi

# the dense stepper side by side with the sparse path: the first 2 s
for p in dense sparse; do
  sed "s/^analysis:$/analysis:\n  stepper: $p/" "$tmp/chain_200_2s.yaml" >"$tmp/chain200_2s_$p.yaml"
done
: >"$tmp/t_dense"
: >"$tmp/t_sparse"
for ((k = 0; k < (quick ? 1 : 3); k++)); do
  for p in dense sparse; do
    once "$tmp/chain200_2s_$p.yaml" >>"$tmp/t_$p"
    cp "$tmp/last_summary.json" "$tmp/s2_$p.json"
  done
done
td=$(median <"$tmp/t_dense") ts=$(median <"$tmp/t_sparse")
echo "stepper_chain200_2s_dense_s,$td,s"
echo "stepper_chain200_2s_sparse_s,$ts,s"
awk -v a="$td" -v b="$ts" 'BEGIN { printf "stepper_chain200_2s_dense_over_sparse,%.4g,x\n", a / b }'
"$py" -c 'import json, sys
d, s = (json.load(open(f))["nonlinear"] for f in sys.argv[1:3])
a, b = d["peaks"]["displacement"][-1], s["peaks"]["displacement"][-1]
sys.exit(0 if d["path"] == "dense" and s["path"] == "sparse" and abs(a - b) <= 1e-9 * abs(a) else 1)' \
  "$tmp/s2_dense.json" "$tmp/s2_sparse.json" ||
  { echo "SELF-CHECK FAILED: chain_200 over 2 s: the dense and sparse roof peaks differ" >&2; fail=1; }
if [ "$t200" != nan ] && ! over "$t200" 13; then
  n=$reps
  t1000=$(if [ $n = 1 ]; then once "$cases/chain_1000.yaml"; else timed "$cases/chain_1000.yaml" 3; fi)
  awk -v a="$t1000" -v b="$t200" 'BEGIN { printf "stepper_chain_scaling,%.4g,x\n", a / b }'
  unit=x
  ratio=$(awk -v a="$t1000" -v b="$t200" 'BEGIN { printf "%.4g", a / b }')
elif [ $quick = 1 ]; then
  echo "# stepper_chain_scaling: skipped in --quick: chain_200 is not under 13 s" >&2
  echo "stepper_chain_scaling,nan,x"
  ratio=nan unit=x
else
  # the dense stepper: the 0.1-s runs (chain_1000's took 20-100 s of CPU on
  # the Zen 1 host: its relay refactors a dense 1000 x 1000 block)
  p200=$(timed "$tmp/chain_200_short.yaml" $reps)
  p1000=$(once "$tmp/chain_1000_short.yaml")
  ratio=$(awk -v a="$p1000" -v b="$p200" 'BEGIN { printf "%.4g", a / b }')
  unit=x_from_0.1s_runs
  echo "stepper_chain_scaling,$ratio,$unit"
  echo "# chain_1000 / chain_200 over the first 0.1 s: $p1000 / $p200 s" >&2
fi
if [ "$ratio" != nan ]; then
  met=missed
  awk -v a="$ratio" 'BEGIN { exit !(a <= 6) }' && met=met
  echo "# stepper_chain_scaling: $ratio ($unit), target <= 6: $met" >&2
fi
figure stepper_chain200_mhf_modal_s chain200_mhf_modal 3
[ -e "$tmp/failed" ] && fail=1
exit $fail
