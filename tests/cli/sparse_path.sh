#!/usr/bin/env bash
# The stepper's sparse path from the tool (issue 23, docs/stepper.md
# section 10): a 72-storey chain (the chain shorthand and the same model as
# Matrix Market files) takes the sparse path by itself; `analysis.stepper:
# dense` forces the dense one and `sparse` the sparse one; summary.json
# says which (`nonlinear.path`), and every nonlinear peak, peak time,
# energy and stuck fraction agrees to 1e-9 between them; a selection of
# outputs (analysis.outputs) gives the same columns' values. A small frame
# stays dense; `analysis.stepper: sparse` runs it sparse, the same answer.
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH"
py=/usr/bin/python3
fail=0
ok() { echo "PASS: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

"$py" - <<'PY'
import math
n = 72
m = [1 + 0.2 * math.sin(0.5 * i) for i in range(n)]
k = [1000 * (1.1 - 0.3 * i / n) for i in range(n)]
L = lambda i: "{%d: 1}" % (i + 1) if i == 0 else "{%d: -1, %d: 1}" % (i, i + 1)
damp = []
for i in range(n):
    if i % 3 == 0:
        damp.append("  - {name: s%d, law: coulomb, mu: 1, gain: 20, brace_stiffness: 2000, L: %s}" % (i + 1, L(i)))
    elif i % 3 == 1:
        damp.append("  - {name: s%d, law: mhf, mu: 0.2, gain: 400, brace_stiffness: 2500, tau: 0.01, L: %s}" % (i + 1, L(i)))
    else:
        damp.append("  - {name: s%d, law: viscous, gain: 2, L: %s}" % (i + 1, L(i)))
damp.append("  - {name: top, law: mhf, mu: 0.2, gain: 300, L: {%d: -1, %d: 1}}" % (n - 2, n))
rest = ("  damping: {rayleigh: {mass: 0.02, stiffness: 0.0004}}\ndampers:\n" + "\n".join(damp) +
        "\nexcitation:\n  synthetic: {pga: 200, duration: 4, dt: 0.01, seed: 3}\nanalysis:\n  dt: 0.002\n")
with open("chain.yaml", "w") as f:
    f.write("name: chain72\nstructure:\n  chain:\n    masses: [%s]\n    stiffnesses: [%s]\n" %
            (", ".join(repr(x) for x in m), ", ".join(repr(x) for x in k)) + rest)
# the same model as Matrix Market files: M diagonal, K tridiagonal
with open("M.mtx", "w") as f:
    f.write("%%%%MatrixMarket matrix coordinate real symmetric\n%d %d %d\n" % (n, n, n))
    for i in range(n):
        f.write("%d %d %r\n" % (i + 1, i + 1, m[i]))
K = {}
for i in range(n):
    K[(i, i)] = K.get((i, i), 0) + k[i]
    if i > 0:
        K[(i - 1, i - 1)] += k[i]
        K[(i, i - 1)] = -k[i]
with open("K.mtx", "w") as f:
    f.write("%%%%MatrixMarket matrix coordinate real symmetric\n%d %d %d\n" % (n, n, len(K)))
    for (i, j), v in sorted(K.items()):
        f.write("%d %d %r\n" % (i + 1, j + 1, v))
with open("market.yaml", "w") as f:
    f.write("name: chain72\nstructure:\n  mass: {matrix_market: M.mtx}\n  stiffness: {matrix_market: K.mtx}\n" + rest)
PY
for p in dense sparse; do
  sed "s/^analysis:$/analysis:\n  stepper: $p/" chain.yaml >"chain_$p.yaml"
done
sed 's/^analysis:$/analysis:\n  outputs: {dofs: [1, 36, 72], dampers: [s1, s35, top]}/' chain.yaml >chain_sel.yaml
for c in chain chain_dense chain_sparse chain_sel market; do
  "$MHF" run "$c.yaml" --method nonlinear -o "out_$c" >/dev/null 2>"err_$c" ||
    bad "mhf run $c.yaml: $(head -n 2 "err_$c")"
done
"$py" - <<'PY' || fail=1
import json, sys
def nl(c):
    return json.load(open("out_%s/summary.json" % c))["nonlinear"]
def close(a, b, what, tol=1e-9):
    if isinstance(a, dict):
        return all(close(a[k], b[k], what + "." + k, tol) for k in a)
    if isinstance(a, list):
        m = max([abs(x) for x in b] + [0.0]) or 1.0
        d = max([abs(x - y) for x, y in zip(a, b)] + [0.0])
        if not (len(a) == len(b) and d <= tol * m):
            print("FAIL: %s differs by %.3g of its largest" % (what, d / m))
            return False
        return True
    if not abs(a - b) <= tol * max(abs(b), 1e-300):
        print("FAIL: %s: %r / %r" % (what, a, b))
        return False
    return True
a, d, s, q, mk = nl("chain"), nl("chain_dense"), nl("chain_sparse"), nl("chain_sel"), nl("market")
good = True
for c, want in (("chain", "sparse"), ("chain_dense", "dense"), ("chain_sparse", "sparse"), ("market", "sparse")):
    p = nl(c)["path"]
    print(("PASS" if p == want else "FAIL") + ": %s.yaml runs the %s path (%s)" % (c, want, p))
    good &= p == want
# (a friction device's force is flat at its capacity while it slides: the
# time of its largest force is a tie between instants, so not compared)
for t in (s, d, a, mk):
    del t["peak_times"]["damper_force"]
for key in ("peaks", "peak_times", "energy_dissipated", "energy"):
    good &= close(s[key], d[key], "sparse vs dense: " + key)
    good &= close(a[key], s[key], "auto vs sparse: " + key, 0.0)
    good &= close(mk[key], a[key], "Matrix Market vs chain: " + key, 1e-12)
# The stuck fractions count steps. A device that carries a rounding-level
# force (an upper storey before the motion reaches it: forces of 1e-20) is
# stuck or sliding by that rounding (docs/stepper.md section 10): the
# counts may differ by the steps of the output samples where the device's
# force is below 1e-9 of its largest (and one sample more), no others.
import csv
rows = list(csv.reader(open("out_chain_dense/nonlinear.csv")))
head, body = rows[0], [[float(x) for x in r] for r in rows[1:]]
names = json.load(open("out_chain_dense/summary.json"))["dampers"]
per = round(json.load(open("out_chain_dense/summary.json"))["dt"] / d["dt_step"])
steps, worst = d["steps"], 0.0
for i, name in enumerate(names):
    col = head.index("f_" + name)
    f = [abs(r[col]) for r in body]
    fm = max(f) or 1.0
    tiny = sum(1 for x in f if x <= 1e-9 * fm)
    dif = abs(s["stick_fraction"][i] - d["stick_fraction"][i]) * steps
    worst = max(worst, dif / (per * (tiny + 1)))
print(("PASS" if worst <= 1.0 else "FAIL") +
      ": stuck steps sparse vs dense differ only at rounding-level forces (worst %.3g of the allowance)" % worst)
good &= worst <= 1.0
# the selected outputs: the same values as the columns of the full run
full = json.load(open("out_chain/summary.json"))
sel = json.load(open("out_chain_sel/summary.json"))
dofs, dms = [0, 35, 71], [0, 34, 72]
for key, idx in (("displacement", dofs), ("absolute_acceleration", dofs), ("damper_deformation", dms), ("damper_force", dms)):
    good &= close(sel["nonlinear"]["peaks"][key], [a["peaks"][key][i] for i in idx], "outputs: " + key, 0.0)
print(("PASS" if good else "FAIL") + ": sparse and dense agree, outputs and inputs alike")
sys.exit(0 if good else 1)
PY
# a small dense model stays dense; forced sparse, the same answer
sed 's/^analysis:$/analysis:\n  stepper: sparse/' "$SRC/cases/frame6/demo.yaml" >frame_sparse.yaml
if grep -q '^  stepper: sparse' frame_sparse.yaml; then
  "$MHF" run "$SRC/cases/frame6/demo.yaml" --method nonlinear -o out_f >/dev/null 2>&1 &&
    "$MHF" run frame_sparse.yaml --method nonlinear -o out_fs >/dev/null 2>&1 ||
    bad "mhf run on the frame demo"
  "$py" -c '
import json, sys
a = json.load(open("out_f/summary.json"))["nonlinear"]; b = json.load(open("out_fs/summary.json"))["nonlinear"]
ok = a["path"] != "sparse" and b["path"] == "sparse"
for k in a["peaks"]:
    m = max(abs(x) for x in a["peaks"][k]) or 1
    ok &= max(abs(x - y) for x, y in zip(a["peaks"][k], b["peaks"][k])) <= 1e-9 * m
print(("PASS" if ok else "FAIL") + ": the frame demo runs %s by itself, sparse when asked, the same peaks" % a["path"])
sys.exit(0 if ok else 1)' || fail=1
else
  echo "SKIP: cases/frame6/demo.yaml has no analysis: line"
fi
exit $fail
