#!/usr/bin/env bash
# Repeated frequencies through the CLI (docs/linear.md, the modal solver's
# checks): two identical uncoupled 3-storey frames have every frequency
# twice. --solver modal must give the direct solver's histories (1e-9 of
# each column's peak), with classical damping (state-space form) and
# without (classical form), and say it used the modal solver; so must it
# for the same frames detuned by 1e-8 and 1e-12 (near-repeated: vectors
# mixed by rounding, made orthogonal pair by pair: summary.json's
# modal_basis.near_error above 0, within its limit, where the twins'
# state-space poles are repeated; 0 where the chains split). A defective
# pencil (a double eigenvalue with one eigenvector) must make --solver
# modal an error that writes nothing, and --solver auto fall back to
# direct with a warning.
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

# largest difference of two CSVs, relative to each column's peak, or with
# a third argument "family" to the largest peak of its family of columns
# (y, a, d_, f_; abs_y, abs_d_: a damper near a node of the motion has small
# columns of its own); phases (arg_) are compared through the values
csv_diff() {
  python3 - "$1" "$2" "${3:-column}" <<'PY'
import csv, re, sys
a = list(csv.reader(open(sys.argv[1])))
b = list(csv.reader(open(sys.argv[2])))
head, a, b = a[0], a[1:], b[1:]
assert len(a) == len(b) and len(a) > 100 and head[0] in ("t", "f_hz")
cols, peak = [], {}
for c in range(1, len(head)):
    if head[c].startswith("arg_"):
        continue
    fam = re.sub(r"(\d+|_[^_]+)$", "", head[c]) if sys.argv[3] == "family" else head[c]
    x = [float(r[c]) for r in a]; y = [float(r[c]) for r in b]
    cols.append((fam, x, y))
    peak[fam] = max(peak.get(fam, 0.0), max(abs(v) for v in x))
worst = 0.0
for fam, x, y in cols:
    worst = max(worst, max(abs(p - q) for p, q in zip(x, y)) / (peak[fam] or 1.0))
print("%.3g" % worst)
PY
}

# variant: name:scale-of-frame-B:damping line
for variant in "modal-damping:1:  damping: {modal: 0.02}" "no-inherent-damping:1:" \
    "detuned-1e-8:1.00000001:  damping: {modal: 0.02}" \
    "detuned-1e-12:1.000000000001:  damping: {modal: 0.02}"; do
  name=${variant%%:*} rest=${variant#*:}
  scale=${rest%%:*} damp=${rest#*:}
  write_case "$SCRATCH/$name.yaml" "$damp" "$scale"
  "$MHF" run "$SCRATCH/$name.yaml" --method linear --solver direct -o "$SCRATCH/$name-direct" >/dev/null
  if "$MHF" run "$SCRATCH/$name.yaml" --method linear --solver modal -o "$SCRATCH/$name-modal" \
      >"$SCRATCH/$name-modal.log" 2>&1 && grep -q "modal solver" "$SCRATCH/$name-modal.log"; then
    d=$(csv_diff "$SCRATCH/$name-direct/linear.csv" "$SCRATCH/$name-modal/linear.csv")
    if python3 -c "import sys; sys.exit(0 if float('$d') <= 1e-9 else 1)"; then
      ok "twin frames ($name): --solver modal = direct to $d of the peaks"
    else
      bad "twin frames ($name): modal differs from direct by $d"
    fi
    # with C, the state-space form: its repeated or near-repeated poles'
    # vectors are mixed and must have been made orthogonal (near_error > 0,
    # within its limit); C = 0: the twin chains split, nothing to do
    ne=$(python3 -c "import json, sys
print(json.load(open(sys.argv[1]))['linear']['modal_basis']['near_error'])" "$SCRATCH/$name-modal/summary.json")
    if [ -n "$damp" ]; then
      want="0 < near_error <= 1e-10"; cond="0 < $ne <= 1e-10"
    else
      want="near_error = 0"; cond="$ne == 0"
    fi
    if python3 -c "import sys; sys.exit(0 if $cond else 1)"; then
      ok "twin frames ($name): summary.json modal_basis $want ($ne)"
    else
      bad "twin frames ($name): summary.json modal_basis near_error $ne, expected $want"
    fi
  else
    bad "twin frames ($name): --solver modal failed: $(head -c 300 "$SCRATCH/$name-modal.log")"
  fi
done

# Other shapes of repeated frequencies, each with modal, Rayleigh and no
# inherent damping, through run and frf: a ring of three equal masses (a
# double frequency) with a damper to the ground or between two masses, a
# ring of four with dampers on two neighbours (on opposite masses they would
# leave a mode undamped), four identical oscillators
# with a damper each (a quadruple eigenvalue of K + jS), and a repeated pair
# coupled only by a damper between them. --solver modal must match direct
# to 1e-10 of the peak of each family of columns (y, a, d_, f_; abs_y,
# abs_d_), and --solver auto must take the modal solver and say so.
python3 - "$SCRATCH" <<'PY'
import sys
out = sys.argv[1]
def case(fname, M, K, damp, dampers):
    L = ["name: shape", "units: {force: kN, length: cm, time: s}", "structure:",
         "  mass: [%s]" % ", ".join(repr(float(m)) for m in M), "  stiffness:"]
    L += ["    - [%s]" % ", ".join(repr(float(v)) for v in r) for r in K]
    if damp:
        L.append("  damping: " + damp)
    L.append("dampers:")
    for i, (g, l) in enumerate(dampers):
        L.append("  - {name: d%d, law: mhf, mu: 0.2, gain: %g, L: {%s}}"
                 % (i, g, ", ".join("%d: %g" % (k + 1, v) for k, v in l.items())))
    # a load along r_i = 1 / i: a symmetric one would leave the relative
    # motions of the symmetric shapes (and their dampers) at rest
    L.append("excitation:\n  synthetic: {pga: 100, duration: 10, dt: 0.01, direction: [%s]}"
             % ", ".join(repr(1.0 / (i + 1)) for i in range(len(M))))
    open("%s/%s.yaml" % (out, fname), "w").write("\n".join(L) + "\n")
k, kg = 500.0, 50.0
ring3 = [[2 * k + kg if i == j else -k for j in range(3)] for i in range(3)]
ring4 = [[2 * k + kg if i == j else (-k if (i - j) % 4 in (1, 3) else 0.0) for j in range(4)]
         for i in range(4)]
iso4 = [[400.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
for tag, damp in (("modal", "{modal: 0.02}"), ("rayleigh", "{rayleigh: {mass: 0.1, stiffness: 0.001}}"),
                  ("none", "")):
    case("ring3-ground-" + tag, [2] * 3, ring3, damp, [(120, {0: 1})])
    case("ring3-between-" + tag, [2] * 3, ring3, damp, [(120, {0: -1, 1: 1})])
    case("ring4-" + tag, [1] * 4, ring4, damp, [(90, {0: 1}), (90, {1: 1})])
    case("iso4-" + tag, [1] * 4, iso4, damp, [(100, {i: 1}) for i in range(4)])
    case("pair-" + tag, [1, 1], [[300.0, 0.0], [0.0, 300.0]], damp, [(80, {0: -1, 1: 1})])
PY
for f in "$SCRATCH"/ring3-*.yaml "$SCRATCH"/ring4-*.yaml "$SCRATCH"/iso4-*.yaml "$SCRATCH"/pair-*.yaml; do
  name=$(basename "$f" .yaml)
  for cmd in run frf; do
    if [ $cmd = run ]; then csvf=linear.csv; set -- --method linear; else csvf=frf.csv; set --; fi
    "$MHF" $cmd "$f" "$@" --solver direct -o "$SCRATCH/$name-$cmd-direct" >/dev/null
    if ! "$MHF" $cmd "$f" "$@" --solver modal -o "$SCRATCH/$name-$cmd-modal" >/dev/null \
        2>"$SCRATCH/$name-$cmd-modal.err"; then
      bad "$name, $cmd: --solver modal failed: $(head -c 300 "$SCRATCH/$name-$cmd-modal.err")"
      continue
    fi
    d=$(csv_diff "$SCRATCH/$name-$cmd-direct/$csvf" "$SCRATCH/$name-$cmd-modal/$csvf" family)
    "$MHF" $cmd "$f" "$@" --solver auto -o "$SCRATCH/$name-$cmd-auto" >"$SCRATCH/$name-$cmd-auto.out" 2>&1
    if python3 -c "import sys; sys.exit(0 if float('$d') <= 1e-10 else 1)" &&
        grep -q "modal solver" "$SCRATCH/$name-$cmd-auto.out"; then
      ok "$name, $cmd: --solver modal = direct to $d of the peaks; auto took the modal solver"
    else
      bad "$name, $cmd: modal differs from direct by $d of the peaks, or auto did not take it:" \
        "$(head -c 300 "$SCRATCH/$name-$cmd-auto.out")"
    fi
  done
done

# K + jS = [[k0 + j 2k, -k], [-k, k0]]: a double eigenvalue k0 + jk with one
# eigenvector x, x^T x = 0 (the damper's S = 4 mu g / pi = 2k)
cat >"$SCRATCH/defective.yaml" <<YAML
name: defective
units: {force: kN, length: cm, time: s}
structure:
  mass: [1, 1]
  stiffness:
    - [1000, -300]
    - [-300, 1000]
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: $(python3 -c 'import math; print(repr(600 * math.pi / 0.8))'), L: {1: 1}}
excitation:
  synthetic: {pga: 100, duration: 10, dt: 0.01}
YAML
if "$MHF" run "$SCRATCH/defective.yaml" --method linear --solver modal -o "$SCRATCH/def-modal" \
    >/dev/null 2>"$SCRATCH/def-modal.err"; then
  bad "defective pencil: --solver modal gave an answer"
elif grep -q "ill-conditioned" "$SCRATCH/def-modal.err" && [ ! -e "$SCRATCH/def-modal/linear.csv" ] &&
    [ "$(wc -l <"$SCRATCH/def-modal.err")" -eq 1 ]; then
  ok "defective pencil: --solver modal is a one-line error saying why, nothing written"
else
  bad "defective pencil: unexpected failure: $(cat "$SCRATCH/def-modal.err")"
fi
"$MHF" run "$SCRATCH/defective.yaml" --method linear --solver auto -o "$SCRATCH/def-auto" \
  >"$SCRATCH/def-auto.out" 2>"$SCRATCH/def-auto.err"
"$MHF" run "$SCRATCH/defective.yaml" --method linear --solver direct -o "$SCRATCH/def-direct" >/dev/null
if grep -q "modal solver not used" "$SCRATCH/def-auto.err" && grep -q "direct solver" "$SCRATCH/def-auto.out" &&
    cmp -s "$SCRATCH/def-auto/linear.csv" "$SCRATCH/def-direct/linear.csv"; then
  ok "defective pencil: auto falls back to direct, says so, and gives direct's answer"
else
  bad "defective pencil: auto did not fall back with a warning"
fi
[ $fails -eq 0 ]
