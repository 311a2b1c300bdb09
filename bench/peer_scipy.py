#!/usr/bin/python3
"""peer_scipy.py - the peer of bench/bench_nonlinear.c: the six-storey frame
of MODEL.md 6.2, Case III (12 MHF dampers, mu = 0.2, g = 490.5 kN/cm), under
El Centro, 60 s, written with SciPy's solve_ivp the way a user would.

What a user has to do to get there with an ODE solver:
  * smooth the set-valued friction law (E2): f = mu g |P| tanh(delta' / eps),
    eps = 0.1 cm/s (0.3 % of the peak storey rates): solve_ivp cannot
    stick, and mu g |P| / eps acts as a large viscous coefficient;
  * update the prior peak P (E4) at the zeros of delta': terminal events,
    one per damper (the two of a storey fire together), with the direction
    of the next crossing, and a restart of the integrator after each one;
  * pick a method: RK45 (the default; LSODA stops with "f(a) and f(b) must
    have different signs" in the event search, Radau and BDF take 3-4 times
    longer for the same answer), rtol 1e-6, atol 1e-8 cm.

The smoothing changes the physics (MODEL.md section 2), and not only by
O(eps): a damper sliding at a rate of order eps carries tanh(rate / eps) of
its capacity instead of all of it, so where several dampers stop or reverse
together (t = 0.62 s here: storeys 4-6) the smoothed model can take another
branch (4 and 5 slide, 6 creeps) than the set-valued one (4 and 5 stick, 6
slides; an acceleration-level complementarity check on mhf's state confirms
that branch). The error against the set-valued reference is therefore about
the same for eps = 0.1, 0.01 and 0.001 (8, 7 and 12 % of the roof peak over
60 s), while before that instant the two agree to 1e-4 - 1e-6. A user who
narrows eps sees nothing gained below 0.1 and keeps it, as this peer does:
it takes half the time of eps = 0.01 (10.4 against 21 s on the Zen 1 host
of bench/README.md), which halves nonlinear_frame6_vs_scipy and keeps
bench/run --quick within its 3 minutes when the host runs slow (--eps 0.01
gives the earlier peer).

The result is compared with mhf's histories written by bench_nonlinear
(--mhf FILE): its reference at dt = 1e-4 (the set-valued model, second order:
100 times closer to the exact solution than the dt = 1e-3 run) and the
dt = 1e-3 run whose time is the one of the line nonlinear_frame6_60s_ms.

Timing: the CPU time of each repeat (time.process_time), median of at least
5 after a 2 s warm-up. With --quick the repeats run in processes of their
own (forked after the warm-up), one more than the cores, so that bench/run
--quick stays within its 3 minutes (on 2 cores: 3 processes for the 5
repeats, 2.5 run times of wall time); on the 2-core VM of bench/README.md
a run took 21.6 and 21.0 s of CPU in a pair and 21.7 s alone, so processes
side by side do not slow each other down, and sharing a core costs each
only the refills of its caches after the switches. The full run keeps them
one at a time.

Prints name,value,unit lines. Self-check (so that a wrong peer cannot look
slow or inaccurate for the wrong reason): over the first 0.6 s, before the
first stop of several dampers together, the SciPy roof history agrees with
the reference within 1e-3 of the peak there (measured 1.0e-4 at eps = 0.1,
5e-5 at 0.01).
"""
import argparse
import functools
import multiprocessing
import os
import sys
import time

import numpy as np
import scipy
import scipy.integrate
import scipy.linalg


def frame6():
    """MODEL.md 6.2 (units kN, cm, s): M, K, C (0.5 % modal) and the 12 rows."""
    Ku = np.array([[3.223, -2.334, 0.3078, -0.0316, 0.0030, 0.0017],
                   [0, 3.655, -1.777, 0.2628, -0.0254, 0.0027],
                   [0, 0, 2.892, -1.605, 0.2226, -0.0209],
                   [0, 0, 0, 2.454, -1.263, 0.1798],
                   [0, 0, 0, 0, 2.045, -0.9818],
                   [0, 0, 0, 0, 0, 0.8178]]) * 1e3
    K = np.triu(Ku) + np.triu(Ku, 1).T
    M = np.diag(np.full(6, 2.527))
    w2, Phi = scipy.linalg.eigh(K, M)
    MP = M @ Phi
    C = MP @ np.diag(2 * 0.005 * np.sqrt(w2)) @ MP.T
    L = np.zeros((12, 6))
    for k in range(12):
        s = k // 2
        c = 0.734718 if s == 0 else 0.794406
        L[k, s] = c
        if s > 0:
            L[k, s - 1] = -c
    return M, K, C, L


def solve(rec_t, rec_a, T, eps, rtol, atol, method, t_out, g=490.5, stops=False):
    """Integrate; returns the displacements at t_out and the number of restarts.

    P is updated (E4) where delta' crosses zero. With stops also where a
    sliding damper comes to rest without reversing (the smoothed law never
    gives delta' = 0 there: a stuck damper creeps at eps atanh(f / mu N)),
    taken as |delta'| falling below 3 eps; it was tried and is not the
    default: it sets P before the true peak and changes little (roof error
    2.7 % instead of 3.3 % over 20 s in Case II).
    """
    M, K, C, L = frame6()
    mu = 0.2
    Minv = np.linalg.inv(M)
    MinvC, MinvK, MinvLT = Minv @ C, Minv @ K, Minv @ L.T
    nd = L.shape[0]
    P = np.zeros(nd)  # prior peaks (E4): zero from rest
    band = 3.0 * eps

    def rhs(t, x):
        y, v = x[:6], x[6:]
        ag = np.interp(t, rec_t, rec_a, right=0.0)
        f = mu * g * np.abs(P) * np.tanh((L @ v) / eps)
        return np.concatenate((v, -MinvC @ v - MinvK @ y - MinvLT @ f - ag))

    # per damper: a zero of delta' (direction: the crossing expected next)
    # and, with stops, entering (armed) or leaving the band |delta'| < band
    def zero_event(i):
        def ev(t, x):
            return L[i] @ x[6:]
        ev.terminal = True
        ev.direction = 0.0
        return ev

    def band_event(i):
        def ev(t, x):
            return abs(L[i] @ x[6:]) - band
        ev.terminal = True
        ev.direction = -1.0
        return ev
    zeros = [zero_event(i) for i in range(nd)]
    bands = [band_event(i) for i in range(nd)] if stops else []
    events = zeros + bands

    x = np.zeros(12)
    t0 = 0.0
    ys = np.zeros((len(t_out), 6))
    restarts = 0
    # from rest (delta' = 0 everywhere): the first record step without
    # events (P = 0 there anyway: the devices are inactive until a peak)
    t1 = min(rec_t[1], T)
    sol = scipy.integrate.solve_ivp(rhs, (t0, t1), x, method=method, rtol=rtol, atol=atol,
                                    dense_output=True)
    sel = (t_out >= t0) & (t_out <= t1)
    ys[sel] = sol.sol(t_out[sel])[:6].T
    x, t0 = sol.y[:, -1], t1
    for i in range(nd):
        r = L[i] @ x[6:]
        zeros[i].direction = -np.sign(r)
        if stops:
            bands[i].direction = -1.0 if abs(r) > band else 1.0
    while t0 < T:
        sol = scipy.integrate.solve_ivp(rhs, (t0, T), x, method=method, events=events,
                                        rtol=rtol, atol=atol, dense_output=True)
        if not sol.success and sol.status != 1:
            raise RuntimeError(sol.message)
        tend = sol.t[-1]
        sel = (t_out >= t0) & (t_out <= tend)
        if sel.any():
            ys[sel] = sol.sol(t_out[sel])[:6].T
        if sol.status != 1:
            break
        te = min(tt[0] for tt in sol.t_events if len(tt))
        fired = [k for k in range(len(events))
                 if len(sol.t_events[k]) and sol.t_events[k][0] <= te + 1e-12]
        xe = sol.y_events[fired[0]][0]
        for k in fired:
            i = k % nd
            if k < nd:  # delta' = 0: E4
                P[i] = L[i] @ xe[:6]
                zeros[i].direction = -zeros[i].direction if zeros[i].direction else \
                    -np.sign(L[i] @ rhs(te, xe)[6:])
            elif bands[i].direction < 0:  # came to rest: E4 again
                P[i] = L[i] @ xe[:6]
                bands[i].direction = 1.0  # watch for leaving the band
            else:  # left the band: watch for the next stop
                bands[i].direction = -1.0
        restarts += 1
        x, t0 = xe, te
    return ys, restarts


def timed_solve(rec_t, rec, T, a, t_out, _k):
    """One timed run: (CPU seconds of this process, histories, restarts)."""
    c0 = time.process_time()
    ys, nev = solve(rec_t, rec, T, a.eps, a.rtol, a.atol, a.method, t_out, stops=a.stops)
    return time.process_time() - c0, ys, nev


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--records", default=os.path.join(os.path.dirname(__file__), "..", "..",
                                                      "shared", "data", "records"))
    ap.add_argument("--mhf", required=True, help="histories written by bench_nonlinear --dump")
    ap.add_argument("--eps", type=float, default=0.1, help="tanh width, cm/s")
    ap.add_argument("--method", default="RK45")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, default=1e-8)
    ap.add_argument("--reps", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=0,
                    help="repeats run this many at a time, one process each (default: 1; "
                         "with --quick, one more than the cores)")
    ap.add_argument("--stops", action="store_true",
                    help="also update P where |delta'| falls below 3 eps (see solve)")
    a = ap.parse_args()

    rec = np.loadtxt(os.path.join(a.records, "elcentro_1940_s00e_caltech_m_s2.txt")) * 100.0
    rec_t = np.arange(len(rec)) * 0.02
    ref = np.loadtxt(a.mhf, delimiter=",", comments="#")
    t_out = ref[:, 0]
    y_ref, y_mhf = ref[:, 1:7], ref[:, 7:13]
    with open(a.mhf) as f:
        head = f.readline()
    mhf_ms = float(head.split("cpu_ms=")[1])
    T = 60.0

    reps = a.reps or 5
    # --quick: one process more than the cores (5 repeats on 2 cores: 2.5
    # run times of wall time instead of 3 in rounds of two; each process
    # still times its own CPU)
    ncpu = len(os.sched_getaffinity(0))
    jobs = a.jobs or (min(reps, ncpu + 1) if a.quick else 1)
    jobs = max(1, jobs)
    solve(rec_t, rec, 2.0, a.eps, a.rtol, a.atol, a.method, t_out[t_out <= 2.0],
          stops=a.stops)  # warm-up (imports, caches)
    job = functools.partial(timed_solve, rec_t, rec, T, a, t_out)
    if jobs > 1:  # forked after the warm-up; each process times its own CPU
        with multiprocessing.get_context("fork").Pool(jobs) as pool:
            res = pool.map(job, range(reps), chunksize=1)
    else:
        res = [job(k) for k in range(reps)]
    times = [r[0] for r in res]
    ys, nev = res[0][1], res[0][2]
    ms = 1e3 * float(np.median(times))

    def roof_err(y):
        return float(np.max(np.abs(y[:, 5] - y_ref[:, 5])) / np.max(np.abs(y_ref[:, 5])))

    def drift_peaks(y):
        d = np.diff(np.hstack((np.zeros((len(y), 1)), y)), axis=1)
        return np.max(np.abs(d), axis=0)

    e_scipy, e_mhf = roof_err(ys), roof_err(y_mhf)
    pk_ref = drift_peaks(y_ref)
    ep_scipy = float(np.max(np.abs(drift_peaks(ys) - pk_ref) / pk_ref))
    ep_mhf = float(np.max(np.abs(drift_peaks(y_mhf) - pk_ref) / pk_ref))
    print(f"nonlinear_frame6_scipy_60s_ms,{ms:.6g},ms")
    print(f"nonlinear_frame6_vs_scipy,{ms / mhf_ms:.6g},x")
    print(f"nonlinear_frame6_scipy_err_roof,{e_scipy:.6g},1")
    print(f"nonlinear_frame6_mhf_err_roof,{e_mhf:.6g},1")
    print(f"nonlinear_frame6_scipy_err_peak_drift,{ep_scipy:.6g},1")
    print(f"nonlinear_frame6_mhf_err_peak_drift,{ep_mhf:.6g},1")
    print(f"nonlinear_frame6_scipy_events,{nev},1")
    print(f"nonlinear_frame6_scipy_eps,{a.eps:.6g},cm/s")
    sys.stderr.write(f"scipy {scipy.__version__} solve_ivp {a.method} rtol {a.rtol} atol {a.atol}"
                     f" tanh eps {a.eps} cm/s: {nev} restarts, {reps} repeats ({jobs} at a time, CPU"
                     f" time of each process), median {ms:.0f} ms"
                     f" (mhf {mhf_ms:.1f} ms)\n")
    early = t_out <= 0.6
    e_early = float(np.max(np.abs(ys[early, 5] - y_ref[early, 5])) /
                    np.max(np.abs(y_ref[early, 5])))
    print(f"nonlinear_frame6_scipy_err_roof_first_0.6s,{e_early:.6g},1")
    if not (e_early <= 1e-3 and e_scipy < 0.5):
        sys.stderr.write(f"SELF-CHECK FAILED: scipy roof history error {e_early:.3g} over the "
                         f"first 0.6 s (bound 1e-3), {e_scipy:.3g} over 60 s\n")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
