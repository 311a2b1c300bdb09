#!/usr/bin/env bash
# bench/linear_scale.sh [--quick] - the linear method at scale (issue 23):
# `mhf run --method linear` as a whole process on the shear chains of
# cases/scale/ (bench/gen_chain.py), every output, its wall time and peak
# resident memory, one `name,value,unit` line per figure on stdout, notes
# on stderr. Called by bench/run; runs alone as well.
#
#  - linear_chain200_s, linear_chain200_rss_mb: chain_200.yaml (a coulomb
#    device on a brace in every storey: the amplitude iteration, 30
#    responses of 800 channels, nfft 72576 at the start).
#  - linear_chain1000_s, linear_chain1000_rss_mb: chain_1000.yaml with its
#    devices as MHF dampers (law mhf, mu 0.2, gain 500, the brace kept:
#    one response, 4000 channels, nfft 188160; the coulomb case itself
#    iterates 30 responses with 727,200-point FFTs: see bench/README.md).
#  - linear_chain200_written_mb, linear_chain1000_written_mb: the size of
#    linear.csv, what the run writes; and linear_chain1000_rss_per_written,
#    peak RSS / written: memory follows what is written (before the
#    windowed transform, every channel's spectrum was held: 6.0 GB at
#    1000 storeys).
#
# Each time is the median of 5 runs (--quick: 1) after a warm-up, on the
# build of bench/run (build-bench, Release), the peak RSS (getrusage of
# the child, monotonic clock for the time) the largest of those runs.
# Every run's top displacement peak must equal the reference within 1e-8
# relative (the dense-solver code's results: chain_200 39.453581831115 cm,
# from the modal solver; the MHF chain_1000 125.730924066357 cm), or it
# prints SELF-CHECK FAILED and the exit status is 1.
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
    echo "bench/linear_scale.sh: unknown option '$a' (--quick)" >&2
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
  echo "bench/linear_scale.sh: $records is missing: skipping the chains" >&2
  exit 0
fi
if [ ! -f "$bld/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$bld" -DCMAKE_BUILD_TYPE=Release -DMHF_BUILD_TESTS=OFF >/dev/null ||
    { echo "bench/linear_scale.sh: cmake failed" >&2; exit 1; }
fi
make -C "$bld" -j"$(nproc)" mhf_cli >/dev/null 2>&1 ||
  { echo "bench/linear_scale.sh: build failed" >&2; exit 1; }
mhf="$bld/mhf"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mhf-linscale.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
for c in chain_200 chain_1000; do
  [ -f "$cases/$c.yaml" ] ||
    { echo "bench/linear_scale.sh: $cases/$c.yaml is missing (bench/gen_chain.py)" >&2; exit 1; }
done
sed 's/law: coulomb, mu: 1, gain: 20/law: mhf, mu: 0.2, gain: 500/' "$cases/chain_1000.yaml" \
  >"$tmp/chain_1000_mhf.yaml"
grep -q 'law: coulomb' "$tmp/chain_1000_mhf.yaml" &&
  { echo "bench/linear_scale.sh: chain_1000.yaml's devices are not as expected" >&2; exit 1; }

once() { # CASE REFERENCE -> "seconds rss_kb written_bytes" of one whole process; checks the top peak
  local out="$tmp/out"
  rm -rf "$out"
  "$py" - "$mhf" "$1" "$records" "$out" "$2" <<'PY' || { : >"$tmp/failed"; echo "nan nan nan"; }
import json, os, resource, subprocess, sys, time
mhf, case, records, out, ref = sys.argv[1:6]
t = time.monotonic()
r = subprocess.run([mhf, "run", case, "--records", records, "--method", "linear", "-o", out],
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
t = time.monotonic() - t
if r.returncode:
    sys.stderr.write("SELF-CHECK FAILED: mhf run %s: %s\n" % (case, r.stderr.decode()[:300]))
    sys.exit(1)
p = json.load(open(os.path.join(out, "summary.json")))["linear"]["peaks"]["displacement"][-1]
if not abs(p - float(ref)) <= 1e-8 * abs(float(ref)):
    sys.stderr.write("SELF-CHECK FAILED: %s: top displacement peak %.15g, not %s\n" % (case, p, ref))
    sys.exit(1)
print("%.4f %d %d" % (t, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss,
                      os.path.getsize(os.path.join(out, "linear.csv"))))
PY
}
figure() { # NAME CASE REFERENCE: NAME_s, NAME_rss_mb, NAME_written_mb
  local name=$1 c=$2 ref=$3 n=5 k
  [ $quick = 1 ] && n=1
  [ $quick = 1 ] || once "$c" "$ref" >/dev/null # warm-up
  for ((k = 0; k < n; k++)); do once "$c" "$ref"; done >"$tmp/runs"
  sort -g "$tmp/runs" | awk -v nm="$name" '{ t[NR] = $1; if ($2 > r) r = $2; w = $3 }
    END { printf "%s_s,%.4g,s\n%s_rss_mb,%.4g,MB\n%s_written_mb,%.4g,MB\n",
          nm, t[int((NR + 1) / 2)], nm, r / 1024, nm, w / 1048576 }'
}
figure linear_chain200 "$cases/chain_200.yaml" 39.453581831115
figure linear_chain1000 "$tmp/chain_1000_mhf.yaml" 125.730924066357 | tee "$tmp/c1000"
awk -F, '$1 == "linear_chain1000_rss_mb" { r = $2 } $1 == "linear_chain1000_written_mb" { w = $2 }
  END { if (w > 0) printf "linear_chain1000_rss_per_written,%.3g,x\n", r / w }' "$tmp/c1000"
[ -e "$tmp/failed" ] && fail=1
exit $fail
