#!/usr/bin/env python3
"""Sweep the feedback gain of the six-storey frame's dampers (MODEL.md 6.2).

Reads Case III (cases/frame6/case3.yaml), makes the same frame with every
damper's gain g set to each value of the sweep, and runs the equivalent
linear (FFT) and the nonlinear (stepper) responses of each. Writes
gain_sweep.csv (gain, peak storey drift and peak damper force, linear and
nonlinear) and, when matplotlib is installed, gain_sweep.png.

    PYTHONPATH=build/python python3 examples/python/gain_sweep.py \\
        --records ../shared/data/records -o out/gain_sweep

The storey drift is y_j - y_{j-1} (y_0 = 0, the ground), its peak the largest
over the storeys and the samples; the damper force the largest |f| of the
twelve devices.
"""
import argparse
import csv
import os
import sys

import numpy as np

import mhf


def frame_with_gain(case, g):
    """The case's frame, record and dampers with every gain set to g."""
    dampers = [mhf.Damper(d.L, law=d.law, mu=d.mu, gain=g, count=d.count, tau=d.tau,
                          brace_stiffness=d.brace_stiffness or None, n_min=d.n_min, name=d.name)
               for d in case.dampers]
    return mhf.Case(case.M, case.K, C=case.C, dampers=dampers, record=case.record, dt=case.dt,
                    direction=case.direction, name="%s g=%g" % (case.name, g), units=case.units)


def peak_drift(r):
    drift = np.diff(np.hstack([np.zeros((r.y.shape[0], 1)), r.y]), axis=1)
    return float(np.max(np.abs(drift)))


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case", nargs="?", default=os.path.join(here, "..", "..", "cases", "frame6",
                                                            "case3.yaml"))
    ap.add_argument("--records", action="append", default=[],
                    help="a folder to look for the record in (repeatable)")
    ap.add_argument("--gains", default="0,25,50,100,200,300,490.5,700,1000",
                    help="comma-separated gains (kN/cm)")
    ap.add_argument("-o", "--output", default="out/gain_sweep")
    ap.add_argument("--no-plot", action="store_true", help="write the CSV only")
    a = ap.parse_args(argv)

    case = mhf.read_case(a.case, records=a.records)
    gains = [float(g) for g in a.gains.split(",")]
    u = case.units
    rows = []
    for g in gains:
        c = frame_with_gain(case, g)
        lin, nl = c.linear(), c.nonlinear()
        rows.append((g, peak_drift(lin), peak_drift(nl), max(lin.peaks["damper_force"]),
                     max(nl.peaks["damper_force"])))
        print("g = %8.6g %s/%s: peak drift %.4g (linear) %.4g (nonlinear) %s, "
              "damper force %.4g / %.4g %s" % (g, u["force"], u["length"], rows[-1][1],
                                               rows[-1][2], u["length"], rows[-1][3],
                                               rows[-1][4], u["force"]))
    os.makedirs(a.output, exist_ok=True)
    path = os.path.join(a.output, "gain_sweep.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["gain", "drift_linear", "drift_nonlinear", "force_linear", "force_nonlinear"])
        w.writerows(rows)
    print("wrote", path)
    if a.no_plot:
        return 0
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: the CSV only")
        return 0
    x = np.array(rows)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(x[:, 0], x[:, 1], "o-", label="linear (E10)")
    ax[0].plot(x[:, 0], x[:, 2], "s--", label="nonlinear")
    ax[0].set(xlabel="gain g (%s/%s)" % (u["force"], u["length"]),
              ylabel="peak storey drift (%s)" % u["length"])
    ax[1].plot(x[:, 0], x[:, 3], "o-", label="linear (E10)")
    ax[1].plot(x[:, 0], x[:, 4], "s--", label="nonlinear")
    ax[1].set(xlabel="gain g (%s/%s)" % (u["force"], u["length"]),
              ylabel="peak damper force (%s)" % u["force"])
    for k in ax:
        k.grid(True)
        k.legend()
    fig.suptitle(case.name + ": the gain sweep")
    fig.tight_layout()
    png = os.path.join(a.output, "gain_sweep.png")
    fig.savefig(png, dpi=120)
    print("wrote", png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
