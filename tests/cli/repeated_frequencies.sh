#!/usr/bin/env bash
# Repeated frequencies through the CLI (docs/linear.md, the modal solver's
# checks): two identical uncoupled 3-storey frames have every frequency
# twice. --solver modal must give the direct solver's histories (1e-9 of
# each column's peak), with classical damping (state-space form) and
# without (classical form), and say it used the modal solver; the same
# frames detuned by 1e-8 (near-repeated) must make --solver modal an error
# and --solver auto fall back to direct with a warning.
set -eu
: "${MHF:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
fails=0
ok() { echo "PASS: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails+1)); }

write_case() { # file damping-line k-scale-of-frame-B
  local f=$1 damp=$2 s=$3
  cat >"$f" <<YAML
name: twin
units: {force: kN, length: cm, time: s}
structure:
  mass: [1, 1, 1, 1, 1, 1]
  stiffness:
    - [ 2000, -1000,     0,     0,     0,     0]
    - [-1000,  2000, -1000,     0,     0,     0]
    - [    0, -1000,  1000,     0,     0,     0]
    - [    0,     0,     0,  $(awk -v s="$s" 'BEGIN{printf "%.12g", 2000*s}'), $(awk -v s="$s" 'BEGIN{printf "%.12g", -1000*s}'),     0]
    - [    0,     0,     0, $(awk -v s="$s" 'BEGIN{printf "%.12g", -1000*s}'),  $(awk -v s="$s" 'BEGIN{printf "%.12g", 2000*s}'), $(awk -v s="$s" 'BEGIN{printf "%.12g", -1000*s}')]
    - [    0,     0,     0,     0, $(awk -v s="$s" 'BEGIN{printf "%.12g", -1000*s}'),  $(awk -v s="$s" 'BEGIN{printf "%.12g", 1000*s}')]
$damp
dampers:
  - {name: a1, law: mhf, mu: 0.2, gain: 200, L: {1: 1}}
  - {name: a2, law: mhf, mu: 0.2, gain: 150, L: {1: -1, 2: 1}}
  - {name: b1, law: mhf, mu: 0.2, gain: 200, L: {4: 1}}
  - {name: b2, law: mhf, mu: 0.2, gain: 150, L: {4: -1, 5: 1}}
excitation:
  synthetic: {pga: 100, duration: 10, dt: 0.01}
YAML
}

# largest difference of two CSVs, relative to each column's peak
csv_diff() {
  python3 - "$1" "$2" <<'PY'
import csv, sys
a = list(csv.reader(open(sys.argv[1])))[1:]
b = list(csv.reader(open(sys.argv[2])))[1:]
assert len(a) == len(b) and len(a) > 100
worst = 0.0
for c in range(1, len(a[0])):
    x = [float(r[c]) for r in a]; y = [float(r[c]) for r in b]
    pk = max(abs(v) for v in x) or 1.0
    worst = max(worst, max(abs(p - q) for p, q in zip(x, y)) / pk)
print("%.3g" % worst)
PY
}

for variant in "modal-damping:  damping: {modal: 0.02}" "no-inherent-damping:"; do
  name=${variant%%:*} damp=${variant#*:}
  write_case "$SCRATCH/$name.yaml" "$damp" 1
  "$MHF" run "$SCRATCH/$name.yaml" --method linear --solver direct -o "$SCRATCH/$name-direct" >/dev/null
  if "$MHF" run "$SCRATCH/$name.yaml" --method linear --solver modal -o "$SCRATCH/$name-modal" \
      >"$SCRATCH/$name-modal.log" 2>&1 && grep -q "modal solver" "$SCRATCH/$name-modal.log"; then
    d=$(csv_diff "$SCRATCH/$name-direct/linear.csv" "$SCRATCH/$name-modal/linear.csv")
    if python3 -c "import sys; sys.exit(0 if float('$d') <= 1e-9 else 1)"; then
      ok "twin frames ($name): --solver modal = direct to $d of the peaks"
    else
      bad "twin frames ($name): modal differs from direct by $d"
    fi
  else
    bad "twin frames ($name): --solver modal failed: $(head -c 300 "$SCRATCH/$name-modal.log")"
  fi
done

write_case "$SCRATCH/near.yaml" "  damping: {modal: 0.02}" 1.00000001
if "$MHF" run "$SCRATCH/near.yaml" --method linear --solver modal -o "$SCRATCH/near-modal" \
    >/dev/null 2>"$SCRATCH/near-modal.err"; then
  bad "detuned by 1e-8: --solver modal gave an answer"
elif grep -q "ill-conditioned" "$SCRATCH/near-modal.err" && [ ! -e "$SCRATCH/near-modal/linear.csv" ]; then
  ok "detuned by 1e-8: --solver modal is an error saying why, nothing written"
else
  bad "detuned by 1e-8: unexpected failure: $(cat "$SCRATCH/near-modal.err")"
fi
"$MHF" run "$SCRATCH/near.yaml" --method linear --solver auto -o "$SCRATCH/near-auto" \
  >"$SCRATCH/near-auto.out" 2>"$SCRATCH/near-auto.err"
if grep -q "modal solver not used" "$SCRATCH/near-auto.err" && grep -q "direct solver" "$SCRATCH/near-auto.out"; then
  ok "detuned by 1e-8: auto falls back to direct and says so"
else
  bad "detuned by 1e-8: auto did not fall back with a warning"
fi
[ $fails -eq 0 ]
