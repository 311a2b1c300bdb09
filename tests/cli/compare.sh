#!/usr/bin/env bash
# `mhf compare` (docs/compare.md): a run against "other" histories made here
# from the run's own nonlinear.csv - shifted in time, scaled, resampled, cut
# short, and written as a CSV with mhf's names or as an OpenSees recorder
# file (whitespace columns, the time first) - with ratio, nrms, correlation
# and lag_s checked against values recomputed independently with NumPy
# (np.interp, np.corrcoef, a brute-force search of the lag); and bad files
# (ragged rows, no numbers, no overlap, a column out of range, times that do
# not increase) refused with FILE:LINE:COL, exit 2, no comparison.json.
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH"
fail=0
ok() { echo "PASS: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

PY=
for p in /usr/bin/python3 python3; do
  if "$p" -c "import numpy" 2>/dev/null; then PY=$p; break; fi
done
if [ -z "$PY" ]; then
  echo "SKIP: no python3 with NumPy to recompute the comparison"
  exit 77
fi

"$MHF" run "$SRC/cases/frame6/demo.yaml" -o run >/dev/null 2>err || { bad "run: $(cat err)"; exit 1; }

# ---- the other histories ----
"$PY" - <<'EOF'
import numpy as np
x = np.loadtxt("run/nonlinear.csv", delimiter=",", skiprows=1)
names = open("run/nonlinear.csv").readline().strip().split(",")
t = x[:, 0]
col = {n: x[:, k] for k, n in enumerate(names)}
# a: CSV with mhf names, other(t) = 0.5 run(t - 0.24), sampled every 0.005 s from t = 1 s
ta = np.arange(1.0, t[-1] - 2.0, 0.005)
keep = ["y1", "y6", "a6", "d_s1a", "f_s1a"]
cols = [np.interp(ta - 0.24, t, col[n]) * 0.5 for n in keep]
with open("other_a.csv", "w") as f:
    f.write("# made from run/nonlinear.csv\n")
    f.write("t," + ",".join(keep) + "\n")
    for k in range(ta.size):
        f.write(",".join(repr(float(v)) for v in [ta[k]] + [c[k] for c in cols]) + "\n")
# b: an OpenSees node recorder with -time: time, then floors 1..6, in metres
# (the run is in cm), every 0.01 s, delayed by 0.1 s, plus a little noise
rng = np.random.default_rng(7)
tb = np.arange(0.0, t[-1], 0.01)
ys = [np.interp(tb - 0.1, t, col["y%d" % i]) / 100.0 for i in range(1, 7)]
ys = [y + 1e-4 * rng.standard_normal(tb.size) * np.max(np.abs(y)) for y in ys]
np.savetxt("other_b.out", np.column_stack([tb] + ys), fmt="%.12e", delimiter=" ")
EOF

check() { # check RUN_CSV OTHER OUT_JSON SCALE FORMAT MAPPING(json: name -> 0-based col) TIMECOL
  "$PY" - "$@" <<'EOF'
import json, sys
import numpy as np
run_csv, other, out, scale, fmt, mapping, tcol = sys.argv[1:8]
scale, mapping, tcol = float(scale), json.loads(mapping), int(tcol)
js = json.load(open(out))
names = open(run_csv).readline().strip().split(",")
r = np.loadtxt(run_csv, delimiter=",", skiprows=1)
if fmt == "csv":
    o = np.loadtxt(other, delimiter=",", skiprows=2)
else:
    o = np.loadtxt(other)
tr, to = r[:, 0], o[:, tcol]
dt = tr[1] - tr[0]
t0, t1 = max(tr[0], to[0]), min(tr[-1], to[-1])
sel = (tr >= t0 - 1e-9 * dt) & (tr <= t1 + 1e-9 * dt)
bad = []
def near(a, b, tol=1e-9):
    return abs(a - b) <= tol * max(abs(b), 1e-300)
if not (near(js["overlap"][0], t0, 1e-12) and near(js["overlap"][1], t1, 1e-12)):
    bad.append("overlap %s against %s" % (js["overlap"], [t0, t1]))
if set(js["columns"]) != set(mapping):
    bad.append("columns %s against %s" % (sorted(js["columns"]), sorted(mapping)))
for name, oc in mapping.items():
    got = js["columns"].get(name)
    if got is None:
        continue
    x = r[sel, names.index(name)]
    y = scale * np.interp(tr[sel], to, o[:, oc])
    osel = (to >= t0 - 1e-9 * dt) & (to <= t1 + 1e-9 * dt)
    pr, po = np.max(np.abs(x)), np.max(np.abs(y))
    want = {"peak_run": pr, "peak_other": po, "ratio": pr / po,
            "peak_other_samples": np.max(np.abs(scale * o[osel, oc])),
            "nrms": np.linalg.norm(x - y) / np.linalg.norm(y),
            "correlation": np.corrcoef(x, y)[0, 1]}
    # the lag: brute force over the shifts within 1 s, run(t) against other(t + s)
    J, m = int(np.floor(1.0 / dt + 1e-9)), x.size
    best, lag = -np.inf, 0.0
    for j in sorted(range(-J, J + 1), key=lambda j: (abs(j), -j)):
        c = np.corrcoef(x[:m - j], y[j:])[0, 1] if j >= 0 else np.corrcoef(x[-j:], y[:m + j])[0, 1]
        if c > best:
            best, lag = c, j * dt
    want["lag_s"] = lag
    for k, v in want.items():
        tol = 1e-9 if k != "lag_s" else 1e-9 * dt
        if not (abs(got[k] - v) <= tol * max(abs(v), 1.0 if k == "lag_s" else 1e-300)):
            bad.append("%s %s: %r, NumPy %r" % (name, k, got[k], v))
if bad:
    print("\n".join(bad))
    sys.exit(1)
print("%d columns as NumPy computes them: %s" % (len(mapping), ", ".join(
    "%s lag %.3g corr %.6f" % (n, js["columns"][n]["lag_s"], js["columns"][n]["correlation"])
    for n in sorted(mapping))))
EOF
}

# 1. the CSV: names matched, --scale, overlap from 1 s, lag 0.24 s
"$MHF" compare run other_a.csv --source nonlinear --scale 2 -o cmp_a >out 2>err \
  && ok "csv: exit 0" || bad "csv: $(cat err)"
res=$(check run/nonlinear.csv other_a.csv cmp_a/comparison.json 2 csv \
  '{"y1": 1, "y6": 2, "a6": 3, "d_s1a": 4, "f_s1a": 5}' 0) \
  && ok "csv: $res" || bad "csv: $res"
"$PY" -c "
import json, sys
j = json.load(open('cmp_a/comparison.json'))
c = j['columns']['y6']
assert j['run'] == 'run' and j['other'] == 'other_a.csv' and j['source'] == 'nonlinear', j
assert abs(c['lag_s'] - 0.24) < 1e-9 and abs(c['ratio'] - 1) < 1e-3 and c['correlation'] < 0.9, c
assert abs(j['overlap'][0] - 1.0) < 1e-12, j['overlap']
" 2>&1 && ok "csv: lag 0.24 s, ratio 1 (correlation at zero lag < 0.9), overlap from 1 s" \
  || bad "csv: the shift, scale or overlap is not found"
grep -q "y6" out && grep -q "lag_s" out && ok "csv: a table on stdout" || bad "csv: table: $(cat out)"

# 2. the OpenSees file: default mapping (y1..y6 after the time), metres -> cm
"$MHF" compare run other_b.out --source nonlinear --scale 100 -o cmp_b >out 2>err \
  && ok "opensees: exit 0" || bad "opensees: $(cat err)"
res=$(check run/nonlinear.csv other_b.out cmp_b/comparison.json 100 opensees \
  '{"y1": 1, "y2": 2, "y3": 3, "y4": 4, "y5": 5, "y6": 6}' 0) \
  && ok "opensees: $res" || bad "opensees: $res"
grep -q '"format": "opensees"' cmp_b/comparison.json && ok "opensees: detected" || bad "opensees: not detected"

# 3. --columns and the linear history (the default source), --format opensees
"$MHF" compare run other_b.out --format opensees --columns y1=2,y6=7 --scale 100 -o cmp_c >out 2>err \
  && ok "--columns y1=2,y6=7: exit 0" || bad "--columns: $(cat err)"
res=$(check run/linear.csv other_b.out cmp_c/comparison.json 100 opensees '{"y1": 1, "y6": 6}' 0) \
  && ok "--columns, linear source: $res" || bad "--columns: $res"
"$PY" -c "
import json; j = json.load(open('cmp_c/comparison.json')); assert j['source'] == 'linear', j" \
  && ok "--source defaults to linear" || bad "--source default"

# 4. --time-column none: rows at the run's step from 0 (the run compared with itself)
cut -d, -f2- run/linear.csv | tail -n +2 | tr ',' ' ' > self.out
"$MHF" compare run self.out --time-column none --columns y6=6 -o cmp_d >/dev/null 2>err \
  && "$PY" -c "
import json; c = json.load(open('cmp_d/comparison.json'))['columns']['y6']
assert c['nrms'] == 0 and c['ratio'] == 1 and c['lag_s'] == 0 and abs(c['correlation'] - 1) < 1e-12, c" \
  && ok "--time-column none: the run against itself: nrms 0, ratio 1, lag 0" || bad "self: $(cat err)"

# 5. the pictures
if "$MHF" compare run other_a.csv --source nonlinear --scale 2 -o cmp_p --plot >/dev/null 2>err; then
  [ -s cmp_p/compare_y6.png ] && [ -s cmp_p/compare_y6.svg ] && ok "--plot: compare_y6.png and .svg" \
    || bad "--plot: $(ls cmp_p)"
else
  bad "--plot: $(cat err)"
fi

# 6. bad files: FILE:LINE:COL, exit 2, nothing written
expect_bad() { # expect_bad NAME PATTERN ARGS...
  local name=$1 pat=$2; shift 2
  rm -rf cmp_bad
  "$MHF" compare run "$@" -o cmp_bad >/dev/null 2>err; local rc=$?
  if [ $rc -eq 2 ] && grep -Eq -- "$pat" err && [ ! -e cmp_bad/comparison.json ]; then
    ok "$name: exit 2: $(head -1 err)"
  else
    bad "$name: exit $rc, no '$pat' or a comparison.json: $(cat err)"
  fi
}
printf 't,y1\n0,1\n0.02,2,3\n' > ragged.csv
expect_bad "ragged rows" "^mhf: ragged.csv:3:8: .*ragged" ragged.csv
printf 't,y1\n' > nonum.csv
expect_bad "no numbers" "^mhf: nonum.csv:1:1: no rows of numbers" nonum.csv
printf 't,y1\n0,1\n0.02,abc\n' > text.csv
expect_bad "a word among numbers" "^mhf: text.csv:3:6: 'abc' is not a finite number" text.csv
printf '1000 1\n1001 2\n1002 3\n' > late.out
expect_bad "no overlap" "^mhf: late.out:1:1: no overlap" late.out
expect_bad "a column out of range" "^mhf: other_b.out:1:1: column 9 is out of range" other_b.out --columns y1=9
printf '0 1\n0.01 2\n0.01 3\n' > back.out
expect_bad "times that do not increase" "^mhf: back.out:3:1: the time 0.01 does not increase" back.out
printf '0 nan\n0.01 2\n' > nan.out
expect_bad "NaN" "^mhf: nan.out:1:3: 'nan' is not a finite number" nan.out
expect_bad "an unknown run column" "the run has no column 'y99'" other_b.out --columns y99=2
expect_bad "a missing file" "missing.csv" missing.csv
expect_bad "a column named twice" "names 'y1' twice" other_b.out --columns y1=2,y1=3
expect_bad "a bad --scale" "--scale needs" other_b.out --scale abc
expect_bad "a bad --source" "--source is linear or nonlinear" other_b.out --source both
"$MHF" compare run >/dev/null 2>err; [ $? -eq 2 ] && ok "no OTHER: exit 2" || bad "no OTHER: $(cat err)"
# a run at a tiny step: the lag search (+-1 s) converted 1 / dt = 5e299 to
# long, undefined behaviour (UBSan's float-cast-overflow; found reviewing the
# reader's callers for fuzz_compare); now clamped to the samples first
mkdir -p tiny && printf 't,y1\n0,0\n2e-300,1\n4e-300,0\n6e-300,-1\n' > tiny/linear.csv
printf 't,y1\n0,0\n2e-300,2\n4e-300,0\n6e-300,-2\n' > tiny.csv
if "$MHF" compare tiny tiny.csv >/dev/null 2>err && "$PY" -c "
import json, sys
c = json.load(open('tiny/comparison.json'))['columns']['y1']
sys.exit(0 if c['lag_s'] == 0 and abs(c['ratio'] - 0.5) < 1e-15 else 1)"; then
  ok "a tiny step: lag 0, ratio 0.5"
else bad "a tiny step: $(cat err) $(cat tiny/comparison.json 2>/dev/null)"; fi
"$MHF" compare --help | grep -q "usage: mhf compare RUN_DIR OTHER" && ok "--help" || bad "--help"

# 7. the bare frame (case1.yaml) against an OpenSees stand-in: OpenSees is not
# installed here, so NumPy integrates the model of examples/opensees/frame6_case1.tcl
# (its K, masses and the spring network read from the .tcl, checked against
# `mhf show --json`; C and the record from mhf) by the same method as the
# .tcl's analysis (Newmark average acceleration at dt / 10) and writes its
# recorder's file (time first, floors 1-6): an independent algorithm, so
# the FFT response must agree with it to the integration error.
if [ -n "${RECORDS:-}" ] && [ -f "$RECORDS/elcentro_1940_s00e_caltech_m_s2.txt" ]; then
  "$MHF" run "$SRC/cases/frame6/case1.yaml" --records "$RECORDS" --method linear -o c1 >/dev/null 2>err \
    || bad "case1: $(cat err)"
  "$MHF" show "$SRC/cases/frame6/case1.yaml" --records "$RECORDS" --json > c1_show.json
  res=$("$PY" - "$SRC/examples/opensees/frame6_case1.tcl" "$RECORDS/elcentro_1940_s00e_caltech_m_s2.txt" <<'EOF2'
import json, re, sys
import numpy as np
tcl = open(sys.argv[1]).read()
m = np.array([float(v) for v in re.search(r"set m \{([^}]*)\}", tcl).group(1).split()])
rows = re.search(r"set K \{(.*?)\n\}", tcl, re.S).group(1)
K = np.array([[float(v) for v in r.split()] for r in re.findall(r"\{([^{}]*)\}", rows)])
show = json.load(open("c1_show.json"))
assert np.array_equal(K, np.array(show["K"])), "the .tcl's K is not the case's"
assert np.array_equal(np.diag(m), np.array(show["M"])), "the .tcl's masses are not the case's"
# the spring network of the .tcl: ground springs of the row sums, -K(i,j) between floors
n = 6
Ks = np.zeros((n, n))
for i in range(n):
    Ks[i, i] += K[i].sum()
    for j in range(i + 1, n):
        k = -K[i, j]
        Ks[i, i] += k; Ks[j, j] += k; Ks[i, j] -= k; Ks[j, i] -= k
assert np.max(np.abs(Ks - K)) < 1e-9 * np.max(np.abs(K)), "the spring network is not K"
C = np.array(show["C"])
ag = np.loadtxt(sys.argv[2]) * 100.0
dt, h = 0.02, 0.002
nsteps = int(round(63.76 / h))
t = np.arange(nsteps + 1) * h
a_g = np.interp(t, np.arange(ag.size) * dt, ag, right=0.0)
M = np.diag(m)
p = -np.outer(a_g, m)  # -M r a_g
Keff = K + 2 / h * C + 4 / h ** 2 * M
Kinv = np.linalg.inv(Keff)
y = np.zeros(n); v = np.zeros(n); a = np.linalg.solve(M, p[0] - C @ v - K @ y)
out = np.zeros((nsteps + 1, n))
for k in range(nsteps):
    rhs = p[k + 1] + M @ (4 / h ** 2 * y + 4 / h * v + a) + C @ (2 / h * y + v)
    y1 = Kinv @ rhs
    v1 = 2 / h * (y1 - y) - v
    a = 4 / h ** 2 * (y1 - y) - 4 / h * v - a
    y, v = y1, v1
    out[k + 1] = y
np.savetxt("frame6_case1_disp.out", np.column_stack([t, out])[1:], fmt="%.10e")
print("the .tcl's K, masses and spring network are the case's")
EOF2
) && ok "OpenSees model: $res" || bad "OpenSees model: $res"
  "$MHF" compare c1 frame6_case1_disp.out -o c1 >out 2>err || bad "case1 compare: $(cat err)"
  "$PY" -c "
import json
j = json.load(open('c1/comparison.json'))
for name, c in j['columns'].items():
    assert abs(c['ratio'] - 1) < 2e-3 and c['nrms'] < 1e-2 and c['correlation'] > 0.9999 \
        and c['lag_s'] == 0, (name, c)
c = j['columns']['y6']
print('y6 ratio %.6f nrms %.2e correlation %.8f' % (c['ratio'], c['nrms'], c['correlation']))
" > res 2>&1 && ok "case1 against Newmark (the .tcl's method): $(cat res)" || bad "case1: $(cat res)"
else
  echo "SKIP (part 7): the shared records are absent"
fi

exit $fail
