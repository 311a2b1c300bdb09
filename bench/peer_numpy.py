#!/usr/bin/python3
"""peer_numpy.py - the peer of `mhf run --method linear`: the same
frequency-domain method (MODEL.md 3, E10; docs/linear.md) written in NumPy
as a user would write it: read the case (PyYAML) and the record
(numpy.loadtxt), assemble M, K, C, S, then batched numpy.linalg.solve over
the bins and numpy.fft, and write the same CSV as mhf's linear.csv.

The method is mhf's: the record piecewise linear between samples, so each
bin's transfer is sum_m H(W + m Ws) sinc^2((W + m Ws) dt / 2) - the
principal term (and the conjugate at the Nyquist bin) solved, the nearest
aliases solved too when the highest mode is above Ws/20, the others by the
high-frequency expansion. The FFT length and the response duration are
given (from mhf's summary.json) so both work on the same grid.

  peer_numpy.py CASE --records DIR --nfft N --duration T [--out CSV]
                [--repeat R] [--check MHF_CSV]

--repeat R: time the computation alone (from the assembled matrices and
the record to the time histories) R times after a warm-up and print
`peer_numpy_compute,<median>,ms`. --check: print the largest difference of the
displacements against mhf's CSV, relative to the peak.
"""
import argparse
import math
import os
import sys
import time

import numpy as np
import yaml


def matrix(v, n=None):
    a = np.array(v, dtype=float)
    if a.ndim == 0:
        a = a.reshape(1, 1)
    if a.ndim == 1:
        a = np.diag(a)
    return a


def read_case(path, record_dirs):
    with open(path) as f:
        cs = yaml.safe_load(f)
    st = cs["structure"]
    M = matrix(st["mass"])
    n = M.shape[0]
    K = matrix(st["stiffness"])
    # modes of (K, M): M^-1/2 K M^-1/2 through the Cholesky factor
    Lc = np.linalg.cholesky(M)
    Li = np.linalg.inv(Lc)
    w2, Q = np.linalg.eigh(Li @ K @ Li.T)
    Phi = Li.T @ Q
    om = np.sqrt(np.maximum(w2, 0))
    C = np.zeros((n, n))
    dmp = st.get("damping", {})
    if "modal" in dmp:
        z = np.broadcast_to(np.array(dmp["modal"], dtype=float), (n,))
        C = M @ Phi @ np.diag(2 * z * om) @ Phi.T @ M
    elif "rayleigh" in dmp:
        C = dmp["rayleigh"]["mass"] * M + dmp["rayleigh"]["stiffness"] * K
    elif "matrix" in dmp:
        C = matrix(dmp["matrix"])
    names, Ls, s, c = [], [], [], []
    for d in cs.get("dampers", []):
        Lr = np.zeros(n)
        if isinstance(d["L"], dict):
            for k, v in d["L"].items():
                Lr[int(k) - 1] = v
        else:
            Lr[:] = d["L"]
        law = d.get("law", "mhf")
        cnt = d.get("count", 1)
        names.append(d["name"])
        Ls.append(Lr)
        s.append({"mhf": 4 / math.pi, "reid": 2 / math.pi}.get(law, 0.0) * d.get("mu", 0) *
                 d.get("gain", 0) * cnt)
        c.append(d["gain"] * cnt if law == "viscous" else 0.0)
    L = np.array(Ls).reshape(len(Ls), n)
    s, c = np.array(s), np.array(c)
    C = C + L.T @ np.diag(c) @ L
    S = L.T @ np.diag(s) @ L
    g = cs["excitation"]["ground"]
    rec = g["record"]
    for d in [os.path.dirname(path)] + record_dirs:
        if os.path.exists(os.path.join(d, rec)):
            rec = os.path.join(d, rec)
            break
    ag = np.loadtxt(rec).ravel() * g.get("scale", 1.0)
    return dict(M=M, K=K, C=C, S=S, L=L, s=s, c=c, names=names, om=om, ag=ag,
                dt=float(g["dt"]), r=np.ones(n))


def respond(p, nfft, duration):
    """Time histories (nout x ...) of y, a, d, f by the FFT method."""
    M, K, C, S, L, s, c, r = p["M"], p["K"], p["C"], p["S"], p["L"], p["s"], p["c"], p["r"]
    dt, ag = p["dt"], p["ag"]
    n = M.shape[0]
    N = nfft
    nb = N // 2 + 1
    nout = int(math.floor(duration / dt + 1e-9)) + 1
    w = 2 * np.pi * np.arange(nb) / (N * dt)
    ws = 2 * np.pi / dt
    wmax = p["om"].max()
    mex = 0 if wmax < ws / 20 else min(8, int(math.ceil(4 * wmax / ws)))
    b = -M @ r
    Minv = np.linalg.inv(M)
    qK, qC, qS = Minv @ K @ r, Minv @ C @ r, Minv @ S @ r

    def H(x):
        sg = np.sign(x)[:, None, None]
        x3 = x[:, None, None]
        A = K[None] - x3 ** 2 * M[None] + 1j * (x3 * C[None] + sg * S[None])
        return np.linalg.solve(A, np.broadcast_to(b, (len(x), n))[..., None])[..., 0]

    half = 0.5 * w * dt
    sn2 = np.sin(half) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        s20 = np.where(w == 0, 1.0, sn2 / half ** 2)
    Y0 = H(w)
    # sums over the exact terms of s2 {Y, sgn Y, x Y, x^2 Y} and of s2
    Ysum = s20[:, None] * Y0
    Yssum = (np.sign(w) * s20)[:, None] * Y0
    Yxsum = (w * s20)[:, None] * Y0
    Y2sum = (w * w * s20)[:, None] * Y0
    s2all = s20.copy()
    # the Nyquist bin: the m = -1 alias is the conjugate of the principal term
    Ynq = np.conj(Y0[-1])
    Ysum[-1] += s20[-1] * Ynq
    Yssum[-1] -= s20[-1] * Ynq
    Yxsum[-1] -= w[-1] * s20[-1] * Ynq
    Y2sum[-1] += w[-1] ** 2 * s20[-1] * Ynq
    s2all[-1] += s20[-1]
    pos = w > 0
    ms = np.array([m for m in range(-64, 65) if m != 0])
    x = w[:, None] + ms[None, :] * ws  # nb x 128
    s2 = np.zeros_like(x)
    s2[pos] = sn2[pos, None] / (0.5 * x[pos] * dt) ** 2
    hf = np.abs(ms)[None, :] > mex
    hf = hf & pos[:, None]
    hf[-1, ms == -1] = False  # the Nyquist conjugate above
    for m in range(-mex, mex + 1):
        if m == 0:
            continue
        sel = pos.copy()
        if m == -1:
            sel[-1] = False
        xm = w[sel] + m * ws
        s2m = sn2[sel] / (0.5 * xm * dt) ** 2
        Ym = H(xm)
        Ysum[sel] += s2m[:, None] * Ym
        Yssum[sel] += (np.sign(xm) * s2m)[:, None] * Ym
        Yxsum[sel] += (xm * s2m)[:, None] * Ym
        Y2sum[sel] += (xm * xm * s2m)[:, None] * Ym
        s2all[sel] += s2m
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = np.where(hf, 1.0 / x, 0.0)
    sgx = np.sign(x)
    P = [None] + [np.sum(np.where(hf, s2 * xi ** q, 0.0), axis=1) for q in range(1, 5)]
    Q = [None] + [np.sum(np.where(hf, sgx * s2 * xi ** q, 0.0), axis=1) for q in range(1, 5)]
    o = lambda v, a: a[:, None] * v[None, :]
    Ysum += o(r, P[2]) + o(qK, P[4]) + 1j * (o(qC, P[3]) + o(qS, Q[4]))
    Yssum += o(r, Q[2]) + o(qK, Q[4]) + 1j * (o(qC, Q[3]) + o(qS, P[4]))
    Yxsum += o(r, P[1]) + o(qK, P[3]) + 1j * (o(qC, P[2]) + o(qS, Q[3]))
    Asum = o(r, s2all) - Y2sum - (o(qK, P[2]) + 1j * (o(qC, P[1]) + o(qS, Q[2])))
    Ag = np.fft.rfft(ag, N)[:, None]
    spec = np.concatenate([Ysum * Ag, Asum * Ag, (Ysum @ L.T) * Ag,
                           1j * ((Yssum @ L.T) * s[None, :] + (Yxsum @ L.T) * c[None, :]) * Ag],
                          axis=1)
    hist = np.fft.irfft(spec, N, axis=0)[:nout]
    return hist, nout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--records", action="append", default=[])
    ap.add_argument("--nfft", type=int, required=True)
    ap.add_argument("--duration", type=float, required=True)
    ap.add_argument("--out")
    ap.add_argument("--repeat", type=int, default=0)
    ap.add_argument("--check")
    a = ap.parse_args()
    p = read_case(a.case, a.records)
    hist, nout = respond(p, a.nfft, a.duration)
    if a.repeat > 0:
        t = []
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            respond(p, a.nfft, a.duration)
            t.append(time.perf_counter() - t0)
        print("peer_numpy_compute,%.6g,ms" % (1e3 * float(np.median(t))))
    if a.out:
        n, nd = p["M"].shape[0], len(p["names"])
        cols = ["t"] + ["y%d" % (i + 1) for i in range(n)] + ["a%d" % (i + 1) for i in range(n)]
        for nm in p["names"]:
            cols += ["d_" + nm, "f_" + nm]
        d, f = hist[:, 2 * n:2 * n + nd], hist[:, 2 * n + nd:]
        df = np.empty((nout, 2 * nd))
        df[:, 0::2], df[:, 1::2] = d, f
        t = np.arange(nout) * p["dt"]
        data = np.column_stack([t, hist[:, :2 * n], df])
        np.savetxt(a.out, data, delimiter=",", header=",".join(cols), comments="", fmt="%.17g")
    if a.check:
        ref = np.loadtxt(a.check, delimiter=",", skiprows=1)
        n = p["M"].shape[0]
        m = min(len(ref), nout)
        y, yr = hist[:m, :n], ref[:m, 1:n + 1]
        print("peer_vs_mhf_rel,%.3g,rel_of_peak" % (np.abs(y - yr).max() / np.abs(yr).max()))


if __name__ == "__main__":
    sys.exit(main())
