#!/usr/bin/env bash
# The three ways of giving a structure (docs/case-format.md) are one model:
# a four-storey chain written as inline rows, as the chain shorthand
# `structure: {chain: {masses, stiffnesses}}`, and as Matrix Market files
# (M as a general array, K as symmetric coordinates in a subfolder, C as a
# symmetric array, each with comments and CRLF line ends) give byte-identical
# summary.json, linear.csv and nonlinear.csv from `mhf run`. A case stored
# in another folder finds its .mtx files relative to itself, not to the
# current directory.
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH/cases/mtx" "$SCRATCH/elsewhere"
cd "$SCRATCH"
fail=0
ok() { echo "PASS: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

# masses 1, 1.5, 2, 0.5; storey stiffnesses 400, 300, 250, 100 (floor 0 the ground)
rest='  damping:
    matrix: [[0.75, -0.25, 0, 0], [-0.25, 0.5, -0.125, 0], [0, -0.125, 0.5, -0.0625], [0, 0, -0.0625, 0.25]]
dampers:
  - {name: d1, law: coulomb, mu: 1, gain: 4, brace_stiffness: 800, L: {1: 1}}
  - {name: d2, law: mhf, mu: 0.5, gain: 100, L: {1: -1, 2: 1}}
  - {name: d4, law: reid, mu: 0.3, gain: 40, L: {3: -1, 4: 1}}
excitation:
  synthetic: {pga: 150, duration: 3, dt: 0.01, seed: 7}
analysis: {dt: 0.0005}'

{ echo 'name: chain4'; echo 'structure:'
  echo '  mass: [1, 1.5, 2, 0.5]'
  echo '  stiffness: [[700, -300, 0, 0], [-300, 550, -250, 0], [0, -250, 350, -100], [0, 0, -100, 100]]'
  echo "$rest"; } > cases/inline.yaml
{ echo 'name: chain4'; echo 'structure:'
  echo '  chain: {masses: [1, 1.5, 2, 0.5], stiffnesses: [400, 300, 250, 100]}'
  echo "$rest"; } > cases/chain.yaml
{ echo 'name: chain4'; echo 'structure:'
  echo '  mass: {matrix_market: M.mtx}'
  echo '  stiffness: {matrix_market: mtx/K.mtx}'
  echo "$rest" | sed 's/^    matrix: .*$/    matrix: {matrix_market: mtx\/C.mtx}/'; } > cases/market.yaml
printf '%%%%MatrixMarket matrix array real general\r\n%% M, column by column\r\n4 4\r\n1\r\n0\r\n0\r\n0\r\n0\r\n1.5\r\n0\r\n0\r\n0\r\n0\r\n2\r\n0\r\n0\r\n0\r\n0\r\n0.5\r\n' > cases/M.mtx
printf '%%%%MatrixMarket matrix coordinate real symmetric\n%% K: the lower triangle, in any order\n\n4 4 7\n4 4 100\n1 1 700\n2 1 -300\n2 2 550\n3 2 -250\n3 3 350\n4 3 -100\n' > cases/mtx/K.mtx
printf '%%%%MatrixMarket matrix array real symmetric\n4 4\n0.75\n-0.25\n0\n0\n0.5\n-0.125\n0\n0.5\n-0.0625\n0.25\n' > cases/mtx/C.mtx

for v in inline chain market; do
  # run from another folder: the .mtx paths start at the case's folder
  (cd elsewhere && "$MHF" run ../cases/$v.yaml -o ../out_$v >/dev/null 2>../stderr_$v)
  rc=$?
  [ $rc -eq 0 ] && ok "$v: mhf run exits 0" || bad "$v: exit $rc: $(cat stderr_$v)"
done
for v in chain market; do
  for f in summary.json linear.csv nonlinear.csv; do
    if [ -s out_inline/$f ] && cmp -s out_inline/$f out_$v/$f; then
      ok "$v: $f identical to the inline rows' ($(wc -l < out_$v/$f) lines)"
    else
      bad "$v: $f differs from the inline rows'"
    fi
  done
done
# the runs did move: a nonzero peak in the summary
grep -q '"y4"' out_inline/summary.json && ok "the summary names y4" || bad "no y4 in summary.json"

# `mhf show` agrees as well (the periods of the same model)
"$MHF" show cases/inline.yaml > show_inline.txt 2>/dev/null
"$MHF" show cases/market.yaml > show_market.txt 2>/dev/null
[ -s show_inline.txt ] && cmp -s show_inline.txt show_market.txt \
  && ok "mhf show: identical for the rows and the .mtx files" || bad "mhf show differs"
exit $fail
