#!/usr/bin/env bash
# `mhf suite` numbers checked independently (docs/suites.md):
#  - the uncontrolled baseline against an exact integration in NumPy (state
#    space, matrix exponential of the piecewise-linear excitation, on a grid
#    4x finer than the record): peaks and RMS to 0.5 % (acceleration peaks:
#    between the record-step samples' maximum and the fine grid's);
#  - the criteria J1-J6, J11, J12 recomputed from the case's per-run values
#    and that independent baseline (1 %), and each J the max over its runs;
#  - the statistics and the accuracy ratios recomputed from the per-run
#    values of suite.csv (to rounding);
#  - homogeneity: the linear baseline at intensity 0.5 is half that at 1.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
/usr/bin/python3 -c 'import numpy' 2>/dev/null || { echo "SKIP: no NumPy in /usr/bin/python3"; exit 77; }
/usr/bin/python3 - <<'PY'
import numpy as np
rng = np.random.default_rng(7)
for name, f0 in (("rec_a", 1.3), ("rec_b", 2.1), ("rec_c", 0.8)):
    n, dt = 1200, 0.01
    t = np.arange(n) * dt
    w = rng.standard_normal(n)
    w = np.convolve(w, np.ones(5) / 5, mode="same")
    a = 150 * w * np.sin(np.pi * t / t[-1]) ** 2 + 80 * np.sin(2 * np.pi * f0 * t) * np.exp(-0.2 * t)
    a[-40:] = 0.0
    np.savetxt(name + ".txt", a, fmt="%.6f")
PY
cat > s.yaml <<EOF2
name: stats
case: $SRC/cases/frame6/case3.yaml
records:
  - {record: rec_a.txt, format: single, dt: 0.01}
  - {record: rec_b.txt, format: single, dt: 0.01, scale: 1.5}
  - {record: rec_c.txt, format: single, dt: 0.01}
  - {synthetic: {pga: 250, duration: 10, dt: 0.01, seed: 4}}
intensities: [0.5, 1]
duration: 20
criteria:
  storey_heights: [400, 380, 360, 360, 340, 320]
  gravity: 981
EOF2
"$MHF" suite s.yaml -o out --jobs 2 > out.txt
/usr/bin/python3 - out <<'PY'
import csv, json, math, sys
import numpy as np
d = sys.argv[1]
s = json.load(open(d + "/suite.json"))
rows = list(csv.DictReader(open(d + "/suite.csv")))
bad = 0
def check(what, cond):
    global bad
    print(("PASS: " if cond else "FAIL: ") + what)
    bad += 0 if cond else 1
def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))

# ---- the frame (MODEL.md 6.2) and an exact integration of the bare frame ----
n = 6
M = np.diag([2.527] * n)
K = 1e3 * np.array([[3.223, -2.334, 0.3078, -0.0316, 0.0030, 0.0017],
                    [-2.334, 3.655, -1.777, 0.2628, -0.0254, 0.0027],
                    [0.3078, -1.777, 2.892, -1.605, 0.2226, -0.0209],
                    [-0.0316, 0.2628, -1.605, 2.454, -1.263, 0.1798],
                    [0.0030, -0.0254, 0.2226, -1.263, 2.045, -0.9818],
                    [0.0017, 0.0027, -0.0209, 0.1798, -0.9818, 0.8178]])
lam, phi = np.linalg.eigh(np.linalg.solve(np.sqrt(M), np.linalg.solve(np.sqrt(M), K).T).T)
om = np.sqrt(lam)
Phi = np.linalg.solve(np.sqrt(M), phi)           # M-normal modes
C = M @ Phi @ np.diag(2 * 0.005 * om) @ Phi.T @ M
r = np.ones(n)
H = np.array([400, 380, 360, 360, 340, 320.0])
A = np.zeros((2 * n, 2 * n)); A[:n, n:] = np.eye(n)
Minv = np.linalg.inv(M); A[n:, :n] = -Minv @ K; A[n:, n:] = -Minv @ C
B = np.zeros(2 * n); B[n:] = -r

def expm(X):
    s = max(0, int(np.ceil(np.log2(max(np.linalg.norm(X, 1), 1e-300)))) + 1)
    Y = X / 2 ** s
    E, T = np.eye(len(X)), np.eye(len(X))
    for k in range(1, 30):
        T = T @ Y / k
        E = E + T
    for _ in range(s):
        E = E @ E
    return E

def response(ag, dt, T, sub=4):
    h = dt / sub
    Z = np.zeros((2 * n + 2, 2 * n + 2))
    Z[:2 * n, :2 * n] = A * h; Z[:2 * n, 2 * n] = B * h; Z[2 * n, 2 * n + 1] = 1.0
    E = expm(Z)
    Ad, G0, G1 = E[:2 * n, :2 * n], E[:2 * n, 2 * n], E[:2 * n, 2 * n + 1]
    nt = int(math.floor(T / h + 1e-9)) + 1
    tt = np.arange(nt) * h
    agf = np.interp(tt, np.arange(len(ag)) * dt, ag, right=0.0)
    agf[tt > (len(ag) - 1) * dt + 1e-12] = 0.0
    x = np.zeros(2 * n); X = np.zeros((nt, 2 * n)); X[0] = x
    for k in range(nt - 1):
        x = Ad @ x + G0 * agf[k] + G1 * (agf[k + 1] - agf[k])
        X[k + 1] = x
    y, v = X[:, :n], X[:, n:]
    a = -(y @ K.T + v @ C.T) @ Minv.T        # absolute: y'' + r a_g
    return y, a, sub

def values(y, a, sub):
    V = a @ (M @ r)
    dr = np.diff(np.hstack([np.zeros((len(y), 1)), y]), axis=1) / H
    def peaks(step):
        return dict(displacement=np.abs(y[::step]).max(0), absolute_acceleration=np.abs(a[::step]).max(0),
                    base_shear=np.abs(V[::step]).max(), drift=np.abs(dr[::step]).max(0))
    def trap_rms(x):                         # the rows at the record step
        x = x[::sub]
        w = np.ones(len(x)); w[0] = w[-1] = 0.5
        return np.sqrt((w[:, None] * x.reshape(len(x), -1) ** 2).sum(0) / (len(x) - 1))
    rm = dict(displacement=trap_rms(y), absolute_acceleration=trap_rms(a),
              base_shear=trap_rms(V)[0], drift=trap_rms(dr))
    return peaks(1), peaks(sub), rm

def record(name, scale):
    return np.loadtxt(name) * scale

recs = {"rec_a": (record("rec_a.txt", 1), 0.01), "rec_b": (record("rec_b.txt", 1.5), 0.01),
        "rec_c": (record("rec_c.txt", 1), 0.01)}
runs = {(u["record"], u["intensity"], u["method"]): u for u in s["runs"]}
base = {}
worst, below, above = {}, 0.0, 0.0
for name, (ag, dt) in recs.items():
    for x in (0.5, 1):
        y, a, sub = response(ag * x, dt, 20.0)
        pk, pk_rows, rm = values(y, a, sub)
        base[(name, x)] = (pk, rm)
        u = runs[(name, x, "baseline")]
        for key in pk:
            got = np.asarray(u["peaks"][key], float)
            # a peak is at least the largest sample and at most the continuous maximum
            below = max(below, float(np.max((pk_rows[key] - got) / pk_rows[key])))
            above = max(above, float(np.max((got - pk[key]) / pk[key])))
            worst[key] = max(worst.get(key, 0), rel(u["rms"][key], rm[key]))
            if key != "absolute_acceleration":
                worst[key] = max(worst[key], rel(got, pk[key]))
for key, w in worst.items():
    check("baseline %s %sRMS vs exact integration: %.2e <= 5e-3" % (key, "" if key == "absolute_acceleration"
          else "peaks and ", w), w <= 5e-3)
check("baseline peaks at least the record-step samples' maxima (exact): %.1e <= 1e-3" % below, below <= 1e-3)
check("baseline peaks at most the continuous maxima (4x finer grid): %.1e <= 5e-3" % above, above <= 5e-3)

# ---- criteria from the independent baseline ----
W = 981 * r @ M @ r
names = ["J1", "J2", "J3", "J4", "J5", "J6", "J11", "J12"]
for meth in ("linear", "nonlinear"):
    cr = s["criteria"][meth]
    per = {(p["record"], p["intensity"]): p for p in cr["per_run"]}
    check("%s: per_run has every run (8)" % meth, len(per) == 8)
    worst_j = 0.0
    for (name, x), (bp, br) in base.items():
        u = runs[(name, x, meth)]
        pk, rm = u["peaks"], u["rms"]
        J = [max(pk["drift"]) / bp["drift"].max(), max(pk["absolute_acceleration"]) / bp["absolute_acceleration"].max(),
             pk["base_shear"] / bp["base_shear"], max(rm["drift"]) / br["drift"].max(),
             max(rm["absolute_acceleration"]) / br["absolute_acceleration"].max(), rm["base_shear"] / br["base_shear"],
             max(pk["damper_force"]) / W, max(pk["damper_deformation"]) / bp["displacement"].max()]
        worst_j = max(worst_j, rel([per[(name, x)][k] for k in names], J))
    check("%s: criteria vs the independent baseline: %.2e <= 1e-2" % (meth, worst_j), worst_j <= 1e-2)
    check("%s: each J is the max over its runs" % meth,
          all(cr[k] == max(p[k] for p in cr["per_run"]) for k in names))

# ---- statistics and accuracy from the per-run values of suite.csv ----
keys = {"displacement": ["y%d" % i for i in range(1, 7)], "absolute_acceleration": ["a%d" % i for i in range(1, 7)],
        "damper_deformation": [c for c in rows[0] if c.startswith("d_")], "damper_force": [c for c in rows[0] if c.startswith("f_")],
        "base_shear": ["base_shear"], "drift": ["drift%d" % i for i in range(1, 7)]}
worst_s = 0.0
for meth in s["methods"]:
    for xs in ("0.5", "1"):
        sel = [u for u in rows if u["method"] == meth and u["intensity"] == xs and u["status"] == "ok"]
        for key, cols in keys.items():
            X = np.array([[float(u[c]) for c in cols] for u in sel])
            st = s["statistics"][meth][xs][key]
            want = dict(median=np.median(X, 0), mean=X.mean(0), min=X.min(0), max=X.max(0))
            if (X > 0).all():
                want["log_std"] = np.log(X).std(0, ddof=1)
            for q, v in want.items():
                got = np.array(st[q], float).reshape(-1)
                worst_s = max(worst_s, rel(got, v.reshape(-1)))
            if st["count"] != len(sel):
                worst_s = 1
check("statistics recomputed from suite.csv: %.1e <= 1e-12" % worst_s, worst_s <= 1e-12)
worst_a = 0.0
for xs in ("0.5", "1"):
    L = {u["record"]: u for u in rows if u["method"] == "linear" and u["intensity"] == xs}
    N = {u["record"]: u for u in rows if u["method"] == "nonlinear" and u["intensity"] == xs}
    for key, cols in keys.items():
        R = np.array([[float(L[k][c]) / float(N[k][c]) for c in cols] for k in L if float(N[k][cols[0]]) != 0])
        acc = s["accuracy"][xs][key]
        if key.startswith("damper_") or True:
            for q, v in (("ratio_median", np.median(R, 0)), ("ratio_min", R.min(0)), ("ratio_max", R.max(0))):
                worst_a = max(worst_a, rel(np.array(acc[q], float).reshape(-1), v))
check("accuracy ratios recomputed: %.1e <= 1e-12" % worst_a, worst_a <= 1e-12)

# ---- homogeneity of the linear baseline ----
h = 0.0
for name in list(recs) + ["synthetic-4"]:
    a, b = runs[(name, 0.5, "baseline")], runs[(name, 1, "baseline")]
    for key in ("displacement", "absolute_acceleration", "base_shear", "drift"):
        h = max(h, rel(np.array(a["peaks"][key]) * 2, b["peaks"][key]))
check("baseline at 0.5 = half the baseline at 1: %.1e <= 1e-9" % h, h <= 1e-9)
sys.exit(1 if bad else 0)
PY
