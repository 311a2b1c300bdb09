#!/usr/bin/env bash
# bench/design.sh [--quick] MHF RECORDS - the design tools' benchmarks
# (issue 21), one `name,value,unit` line each, whole processes, the median
# of 5 runs after a warm-up, each run's result checked:
#  - spectrum_elcentro_100x6_s: cases/spectra/elcentro_mhf.yaml (100
#    periods 0.05-5 s, 6 alpha values, both methods), --jobs 1; check: 1200
#    rows, every number finite, psa = omega^2 sd;
#  - design_frame6_nonlinear_s: Case III (cases/frame6/case3.yaml) on El
#    Centro, a nonlinear drift design (drift = 0.007, storeys 350 cm);
#    check: feasible, the nonlinear drift within 0.5 % of the target.
# Target (issue 21): <= 1.5 s and <= 0.5 s. bench/run calls it.
set -u -o pipefail
[ "${1:-}" = "--quick" ] && shift
mhf=${1:?usage: bench/design.sh [--quick] MHF RECORDS}
records=${2:?usage: bench/design.sh [--quick] MHF RECORDS}
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mhf-bench-design.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
if [ ! -d "$records" ]; then
  echo "bench/design.sh: $records is missing: skipping" >&2
  exit 0
fi
fail=0
median_s() { # command...: prints the median wall time of 5 runs after a warm-up, s
  "$@" >/dev/null 2>&1
  local ts=()
  for k in 1 2 3 4 5; do
    local t0 t1
    t0=$(date +%s%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s%N)
    ts+=($(((t1 - t0) / 1000)))
  done
  printf '%s\n' "${ts[@]}" | sort -n | sed -n 3p | awk '{ printf "%.4g\n", $1 / 1e6 }'
}
sp=("$mhf" spectrum "$root/cases/spectra/elcentro_mhf.yaml" --records "$records" --jobs 1 -o "$tmp/sp")
t=$(median_s "${sp[@]}")
/usr/bin/python3 - "$tmp/sp/spectrum.csv" <<'PY' || { echo "SELF-CHECK FAILED: spectrum_elcentro_100x6" >&2; exit 1; }
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 1200, len(rows)
for r in rows:
    w = 2 * math.pi / float(r["period"])
    assert all(math.isfinite(float(r[k])) for k in ("sd", "psv", "psa", "sa", "force"))
    assert float(r["psa"]) == w * w * float(r["sd"])
PY
echo "spectrum_elcentro_100x6_s,$t,s"
H=350,350,350,350,350,350
ds=("$mhf" design "$root/cases/frame6/case3.yaml" --records "$records" --target drift=0.007
  --storey-heights $H --method nonlinear -o "$tmp/ds")
t=$(median_s "${ds[@]}")
"$mhf" run "$tmp/ds/design.yaml" --method nonlinear -o "$tmp/ds_run" >/dev/null 2>&1
/usr/bin/python3 - "$tmp/ds" "$tmp/ds_run" <<'PY' || { echo "SELF-CHECK FAILED: design_frame6_nonlinear" >&2; exit 1; }
import csv, json, sys
d = json.load(open(sys.argv[1] + "/design.json"))
assert d["feasible"], d
best = 0.0
for r in csv.DictReader(open(sys.argv[2] + "/nonlinear.csv")):
    y = [float(r["y%d" % i]) for i in range(1, 7)]
    best = max(best, max(abs(y[i] - (y[i - 1] if i else 0.0)) / 350.0 for i in range(6)))
assert abs(best - 0.007) <= 0.005 * 0.007, best
PY
echo "design_frame6_nonlinear_s,$t,s"
exit $fail
