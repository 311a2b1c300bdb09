"""Independent SDOF references for the spectrum tests (docs/design.md).

nonlinear(): an event-driven integrator of
    y'' + c y' + k y + f = -a_g(t),   unit mass,
with f the MHF friction force mu g |P| sgn(y') (E5) or passive Coulomb
friction mu N sgn(y'), set-valued while stuck (E2). Between events the
motion is the closed-form solution of a damped oscillator under a linear
load (a_g piecewise linear); the instants where y' = 0 are found by
bisection on that closed form, so peaks (the extrema of y) are exact.
No code of mhf is used.

linear(): the equivalent linear oscillator of E10 by NumPy's FFT, the
record taken as piecewise linear (sinc^2 on the principal band), with the
coulomb equivalent found by the fixed point d_eff = 0.65 peak |y|.
"""
import math

import numpy as np


def _closed(y0, v0, p0, p1, k, c, tau):
    """y, v at tau of y'' + c y' + k y = p0 + p1 t from (y0, v0)."""
    B = p1 / k
    A = (p0 - c * B) / k
    w = math.sqrt(k)
    z = c / (2 * w)
    s = z * w
    wd = w * math.sqrt(1 - z * z)
    z0 = y0 - A
    dz0 = v0 - B
    C1, C2 = z0, (dz0 + s * z0) / wd
    e = math.exp(-s * tau)
    co, si = math.cos(wd * tau), math.sin(wd * tau)
    y = A + B * tau + e * (C1 * co + C2 * si)
    v = B + e * ((-s * C1 + wd * C2) * co + (-s * C2 - wd * C1) * si)
    return y, v


def nonlinear(ag, dt, T, zeta, law, param, pga, duration):
    w = 2 * math.pi / T
    k, c = w * w, 2 * zeta * w
    g = param * k          # mhf: mu = 1, mu g = alpha k
    N0 = param * pga       # coulomb: mu = 1
    cap_of = (lambda P: g * abs(P)) if law == "mhf" else (lambda P: N0)
    npts = len(ag)
    nsamp = int(math.floor(duration / dt + 1e-9))

    def agf(t):
        kk = int(math.floor(t / dt))
        if kk >= npts - 1:
            return ag[-1] if kk == npts - 1 and t == (npts - 1) * dt else 0.0
        r = t / dt - kk
        return ag[kk] * (1 - r) + ag[kk + 1] * r

    nsub = max(1, int(math.ceil(dt / (T / 60))))
    h = dt / nsub
    y = v = 0.0
    P = 0.0
    stuck, sgn = True, 0.0
    sd = sa = fm = sa_samples = 0.0
    t = 0.0
    for step in range(nsamp * nsub):
        t1 = (step + 1) * h
        # the load is linear on [t, t1] (a sample interval holds whole substeps;
        # past the record a_g is 0, with a jump at the last sample)
        a0 = agf(t + 1e-12 * h) if t > 0 else agf(0.0)
        a1 = agf(t1 - 1e-12 * h)
        tt = t
        while tt < t1 - 1e-15:
            frac0 = (tt - t) / h
            ag0 = a0 + (a1 - a0) * frac0
            slope = (a1 - a0) / h
            rem = t1 - tt
            cap = cap_of(P)
            if stuck:
                # f_req = -a_g - k y, linear in time; leave when |f_req| > cap
                f0, f1 = -ag0 - k * y, -(ag0 + slope * rem) - k * y
                sa = max(sa, abs(ag0), abs(ag0 + slope * rem))
                fm = max(fm, min(abs(f0), cap), min(abs(f1), cap))
                sd = max(sd, abs(y))
                if abs(f0) > cap:
                    tau = 0.0
                elif abs(f1) <= cap:
                    tt = t1
                    continue
                else:
                    df = (f1 - f0) / rem
                    target = cap if f1 > 0 else -cap
                    tau = (target - f0) / df
                tt += tau
                fq = -(a0 + (a1 - a0) * (tt - t) / h) - k * y
                stuck, sgn = False, (1.0 if fq > 0 else -1.0)
                continue
            f = sgn * cap
            p0, p1 = -ag0 - f, -slope

            def vel(x):
                return _closed(y, v, p0, p1, k, c, x)[1]
            # first sign change of v against sgn on (0, rem]
            M = 8
            prev, hit = 0.0, None
            for q in range(1, M + 1):
                x = rem * q / M
                if vel(x) * sgn <= 0:
                    hit = (prev, x)
                    break
                prev = x
            if hit is None:
                yn, vn = _closed(y, v, p0, p1, k, c, rem)
                for x in (rem * 0.5, rem):
                    yy, vv = _closed(y, v, p0, p1, k, c, x)
                    sd = max(sd, abs(yy))
                    sa = max(sa, abs(c * vv + k * yy + f))
                fm = max(fm, abs(f))
                y, v, tt = yn, vn, t1
                continue
            lo, hi = hit
            for _ in range(80):
                mid = 0.5 * (lo + hi)
                if vel(mid) * sgn > 0:
                    lo = mid
                else:
                    hi = mid
            ye, _ve = _closed(y, v, p0, p1, k, c, hi)
            sd = max(sd, abs(ye))
            sa = max(sa, abs(k * ye + f))
            fm = max(fm, abs(f))
            y, v, tt = ye, 0.0, tt + hi
            # a peak: P jumps to y, then stick or slide on
            P = ye
            cap = cap_of(P)
            age = a0 + (a1 - a0) * (tt - t) / h
            fq = -age - k * y
            if abs(fq) <= cap:
                stuck = True
            else:
                sgn = 1.0 if fq > 0 else -1.0
        t = t1
        if (step + 1) % nsub == 0:  # a sample instant: the value there
            if stuck:
                sa_k = abs(a1 if t1 < (npts - 1) * dt + 1e-9 else agf(t1))
            else:
                sa_k = abs(c * v + k * y + sgn * cap_of(P))
            sa_samples = max(sa_samples, sa_k)
    return {"sd": sd, "sa": sa, "force": fm, "sa_samples": sa_samples}


def linear(ag, dt, T, zeta, law, param, pga, duration, nfft=1 << 17):
    w = 2 * math.pi / T
    k, c = w * w, 2 * zeta * w
    a = np.zeros(nfft)
    a[: len(ag)] = ag
    A = np.fft.rfft(a)
    W = 2 * math.pi * np.fft.rfftfreq(nfft, dt)
    sinc2 = np.sinc(W * dt / (2 * math.pi)) ** 2
    Apl = A * sinc2
    nout = int(math.floor(duration / dt + 1e-9)) + 1

    def respond(s):
        H = -1.0 / (k - W * W + 1j * c * W + 1j * np.sign(W) * s)
        Y = H * Apl
        y = np.fft.irfft(Y, nfft)[:nout]
        F = 1j * np.sign(W) * s * Y
        f = np.fft.irfft(F, nfft)[:nout]
        # absolute acceleration from equilibrium: -(c y' + k y + f)
        aa = np.fft.irfft(-(1j * c * W + k) * Y - F, nfft)[:nout]
        return y, f, aa

    if law == "mhf":
        s = 4 * param * k / math.pi
    else:
        s = 0.0
        y, f, aa = respond(0.0)
        d = 0.65 * np.max(np.abs(y))
        N = param * pga
        for _ in range(400):
            s = min(4 * N / (math.pi * d), 1e6 * k) if N > 0 else 0.0
            y, f, aa = respond(s)
            dn = 0.65 * np.max(np.abs(y))
            if abs(dn - d) <= 1e-9 * d or N == 0:
                break
            d = math.sqrt(d * dn)
    y, f, aa = respond(s)
    return {"sd": float(np.max(np.abs(y))), "sa": float(np.max(np.abs(aa))),
            "force": float(np.max(np.abs(f)))}
