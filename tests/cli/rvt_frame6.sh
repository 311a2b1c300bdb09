#!/usr/bin/env bash
# `mhf rvt` on the six-storey frame, Case III under Kanai-Tajimi and
# Clough-Penzien and Case I (bare frame) under Kanai-Tajimi, against an independent quadrature (NumPy: the transfer
# functions solved on a dense grid of 6.5e4 frequencies, trapezoid rule,
# absolute acceleration as r - W^2 Y rather than mhf's equilibrium form):
# every spectral moment of every output within 1e-5 (the issue asks 0.5 %;
# the trapezoid itself is good to about 1e-7 on this grid),
# and the peak factors recomputed from the formulas of docs/stochastic.md
# within 1e-6. Also the rvt.json keys and the rvt.csv columns (contract).
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
PY=/usr/bin/python3
$PY -c "import numpy, yaml" 2>/dev/null || { echo "SKIP: /usr/bin/python3 with NumPy and PyYAML is needed"; exit 77; }
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
kt="$SRC/cases/stochastic/frame6_kt.yaml"
sed -e 's/model: kanai-tajimi/model: clough-penzien/' -e 's/^    zeta_g: 0.6/    zeta_g: 0.6\n    omega_f: 1.6\n    zeta_f: 0.6/' \
  -e 's/^name: .*/name: frame6-case3-cp/' "$kt" >"$SCRATCH/frame6_cp.yaml"
# Case I (no friction: 0.5 % inherent damping only, the narrowest peaks)
sed -e 's/gain: 490.5/gain: 0/' -e 's/^name: .*/name: frame6-case1-kt/' "$kt" >"$SCRATCH/frame6_case1.yaml"
fails=0
for c in "$kt" "$SCRATCH/frame6_cp.yaml" "$SCRATCH/frame6_case1.yaml"; do
  o="$SCRATCH/out_$(basename "$c" .yaml)"
  for pf in der-kiureghian vanmarcke davenport; do
    "$MHF" rvt "$c" -o "${o}_$pf" --peak-factor "$pf" >"${o}_$pf.stdout"
  done
  $PY - "$c" "$o" <<'PY' || fails=$((fails+1))
import csv, json, math, sys
import numpy as np, yaml
case, out = sys.argv[1], sys.argv[2]
cs = yaml.safe_load(open(case)); js = json.load(open(out + "_der-kiureghian/rvt.json"))
top = set(js) >= {"case", "psd", "linearization", "peak_factor_method", "duration", "responses", "quadrature", "warnings"}
st = cs["structure"]; n = len(st["mass"])
M = np.diag(st["mass"]).astype(float); K = np.array(st["stiffness"], float)
w2, X = np.linalg.eigh(np.diag(1 / np.sqrt(np.diag(M))) @ K @ np.diag(1 / np.sqrt(np.diag(M))))
Phi = np.diag(1 / np.sqrt(np.diag(M))) @ X          # M-normal modes
om = np.sqrt(w2); z = st["damping"]["modal"]
C = M @ Phi @ np.diag(2 * z * om) @ Phi.T @ M
Ls, ss, names = [], [], []
for d in cs["dampers"]:
    L = np.zeros(n)
    for k, v in d["L"].items(): L[int(k) - 1] = v
    Ls.append(L); ss.append(4 * d["mu"] * d["gain"] / math.pi); names.append(d["name"])
Ls = np.array(Ls); ss = np.array(ss); S = (Ls.T * ss) @ Ls
p = cs["excitation"]["psd"]; S0, wg, zg = p["S0"], p["omega_g"], p["zeta_g"]
def psd(W):
    v = S0 * (wg**4 + 4 * zg**2 * wg**2 * W**2) / ((wg**2 - W**2)**2 + 4 * zg**2 * wg**2 * W**2)
    if p["model"] == "clough-penzien":
        wf, zf = p["omega_f"], p["zeta_f"]
        v = v * W**4 / ((wf**2 - W**2)**2 + 4 * zf**2 * wf**2 * W**2)
    return v
W = np.concatenate([np.linspace(0, 300, 60001), np.geomspace(300, 3e4, 5001)[1:]])
r = np.ones(n)
A = -W[:, None, None]**2 * M + 1j * W[:, None, None] * C + K + 1j * S
Y = np.linalg.solve(A, np.broadcast_to(-(M @ r), (len(W), n))[..., None])[..., 0]
acc = r - W[:, None]**2 * Y
dd = Y @ Ls.T; ff = 1j * ss * dd; V = acc @ (M @ r)
outs = {"displacement": Y, "absolute_acceleration": acc, "damper_deformation": dd, "damper_force": ff, "base_shear": V[:, None]}
ph = psd(W); worst = 0; where = ""
def trap(y): return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(W)))
# the ground variance: the grid plus its W^-2 tail beyond the last point
var = 2 * trap(ph) + 2 * ph[-1] * W[-1]
e = abs(var - js["psd"]["variance"]) / var
if e > worst: worst, where = e, "ground variance"
for key, H in outs.items():
    lam_js = js["responses"][key]["lambda"]
    lam_js = [lam_js] if key == "base_shear" else lam_js
    for j in range(H.shape[1]):
        g = np.abs(H[:, j])**2 * ph
        for i in range(3):
            ref = 2 * trap(W**i * g)
            e = abs(lam_js[j][i] - ref) / ref if ref else abs(lam_js[j][i]) / 1e-300
            if e > worst: worst, where = e, "%s %d lambda_%d" % (key, j + 1, i)
# peak factors from the formulas, independently of mhf's code
def pfac(nu, dl, T):
    N = nu * T
    asym = lambda x: (lambda s: s + 0.5772156649015329 / s)(math.sqrt(2 * math.log(max(x, 1.33))))
    if pf == "davenport": return asym(N)
    if pf == "der-kiureghian":
        Ne = max(2.1, 2 * dl * N) if dl <= 0.1 else (1.63 * dl**0.45 - 0.38) * N if dl <= 0.69 else N
        return asym(Ne)
    rr = np.linspace(0, math.sqrt(2 * math.log(max(N, 1))) + 12, 200001)
    de = dl**1.2
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        F = (1 - np.exp(-rr**2 / 2)) * np.exp(-N * (1 - np.exp(-math.sqrt(math.pi / 2) * de * rr)) / np.expm1(rr**2 / 2))
    F[0] = 0.0
    return float(np.sum(0.5 * ((1 - F)[1:] + (1 - F)[:-1]) * np.diff(rr)))
pw = 0; T = js["duration"]
for pf in ("der-kiureghian", "vanmarcke", "davenport"):
  jp = json.load(open(out + "_" + pf + "/rvt.json"))
  top = top and jp["peak_factor_method"] == pf
  for key in outs:
    R = jp["responses"][key]
    lam = [R["lambda"]] if key == "base_shear" else R["lambda"]
    pk = [R["peak"]] if key == "base_shear" else R["peak"]
    for j, l in enumerate(lam):
        if l[0] == 0:  # an output that never moves (Case I's damper forces)
            pw = max(pw, abs(pk[j]) * 1e300)
            continue
        nu = math.sqrt(l[2] / l[0]) / math.pi; dl = math.sqrt(max(0, 1 - l[1]**2 / (l[0] * l[2])))
        want = pfac(nu, dl, T) * math.sqrt(l[0])
        pw = max(pw, abs(pk[j] - want) / want)
hdr = next(csv.reader(open(out + "_der-kiureghian/rvt.csv")))
want_hdr = ["f_hz", "G_ag"] + ["G_y%d" % (i + 1) for i in range(n)] + ["G_a%d" % (i + 1) for i in range(n)] \
    + ["G_d_" + s for s in names] + ["G_f_" + s for s in names]
ok = worst <= 1e-5 and pw <= 1e-6 and top and hdr == want_hdr
print(("PASS" if ok else "FAIL") + ": %s: moments vs NumPy trapezoid worst %.3g at %s (tol 1e-5); peaks of the three methods vs formulas %.3g (tol 1e-6); keys %s, columns %s"
      % (js["case"], worst, where, pw, top, hdr == want_hdr))
sys.exit(0 if ok else 1)
PY
done
echo "$((3-fails)) passed, $fails failed"
[ $fails -eq 0 ]
