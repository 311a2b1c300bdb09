"""Tests of the mhf Python module (docs/python.md), run by ctest (python.pytest).

Environment (set by ctest): MHF the CLI binary, SRC the source tree, RECORDS
the shared earthquake records (tests that need them skip when absent),
SCRATCH a scratch folder. PYTHONPATH holds build/python.

What is checked, and against what:
  - the CLI: every case of cases/ run by `mhf run` and by the module gives
    the same peaks, energies, steps and histories to 1e-12 (relative to the
    column's peak: the two are the same code, so only the summation order
    of a threaded BLAS may differ);
  - closed forms: E13 through frf (SDOF), E11 through a free vibration
    (with its second-order convergence), E8 through describe, E9 through S;
  - a case from arrays equals the same case read from its YAML file;
  - errors: attributes, classes, and bad arrays that must not crash;
  - the GIL: released during a run (another thread progresses), and the
    timing of two threads against one;
  - reference counts and memory that do not grow over repeated calls.
"""
import gc
import json
import math
import os
import subprocess
import sys
import threading
import time
import tracemalloc

import numpy as np
import pytest

import mhf

SRC = os.environ.get("SRC", os.path.join(os.path.dirname(__file__), "..", ".."))
MHF = os.environ.get("MHF", os.path.join(SRC, "build", "mhf"))
RECORDS = os.environ.get("RECORDS", os.path.join(SRC, "..", "shared", "data", "records"))
HAVE_RECORDS = os.path.isfile(os.path.join(RECORDS, "elcentro_1940_s00e_caltech_m_s2.txt"))
need_records = pytest.mark.skipif(not HAVE_RECORDS,
                                  reason="the shared records (%s) are absent" % RECORDS)

# 1e-12: the module and the CLI run the same library code; they may differ
# by the summation order of BLAS (threaded in Python, one thread in the
# CLI), a few ulps of the largest value of a column.
REL = 1e-12


def case_path(rel):
    return os.path.join(SRC, "cases", rel)


def run_cli(case, out):
    subprocess.run([MHF, "run", case, "-o", out, "--records", RECORDS], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def close(a, b, rel=REL):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    scale = max(np.max(np.abs(b)) if b.size else 0.0, 1e-300)
    err = np.max(np.abs(a - b)) / scale if a.size else 0.0
    assert err <= rel, "relative difference %g > %g" % (err, rel)


def history_cols(csv, n, nd):
    """t, y, a, d, f of a linear.csv / nonlinear.csv with every column."""
    x = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)
    return (x[:, 0], x[:, 1:1 + n], x[:, 1 + n:1 + 2 * n], x[:, 1 + 2 * n::2],
            x[:, 2 + 2 * n::2])


CASES = ["frame6/demo.yaml"] + ["frame6/case%d.yaml" % k for k in (1, 2, 3)] + \
    ["sdof/alpha_%s.yaml" % a for a in ("0.00", "0.05", "0.15", "0.30", "0.40", "0.50")]


@pytest.mark.parametrize("rel", CASES)
def test_equals_cli(rel, tmp_path):
    """case.linear() and case.nonlinear() give summary.json's values, and the CSVs' rows."""
    if rel != "frame6/demo.yaml" and not HAVE_RECORDS:
        pytest.skip("the shared records are absent")
    s = run_cli(case_path(rel), str(tmp_path))
    c = mhf.read_case(case_path(rel), records=[RECORDS])
    lin, nl = c.linear(), c.nonlinear()
    assert c.n == s["n"] and [d.name for d in c.dampers] == s["dampers"]
    for key in ("displacement", "absolute_acceleration", "damper_deformation", "damper_force"):
        close(lin.peaks[key], s["linear"]["peaks"][key])
        close(nl.peaks[key], s["nonlinear"]["peaks"][key])
    for key in ("nfft", "solver"):
        assert lin.info[key] == s["linear"][key]
    close(lin.info["pad_s"], s["linear"]["pad_s"])
    close(lin.info["padding_energy_fraction"], s["linear"]["padding_energy_fraction"], 1e-9)
    assert nl.info["steps"] == s["nonlinear"]["steps"]
    assert nl.info["path"] == s["nonlinear"]["path"]
    close(nl.info["dt_step"], s["nonlinear"]["dt_step"])
    close(nl.info["energy_balance_error"], s["nonlinear"]["energy_balance_error"], 1e-9)
    close(nl.info["stick_fraction"], s["nonlinear"]["stick_fraction"])
    close(nl.info["energy_dissipated"], s["nonlinear"]["energy_dissipated"])
    close(lin.info["duration"], s["duration"])
    close(lin.info["dt"], s["dt"])
    assert lin.info["warnings"] + nl.info["warnings"] == s["warnings"]
    n, nd = c.n, len(s["dampers"])
    for resp, csv in ((lin, "linear.csv"), (nl, "nonlinear.csv")):
        t, y, a, d, f = history_cols(os.path.join(str(tmp_path), csv), n, nd)
        close(resp.t, t)
        close(resp.y, y)
        close(resp.a, a)
        close(resp.d, d)
        close(resp.f, f)


TWO_STOREY = """structure: {mass: [1.0, 1.0], stiffness: [[80.0, -40.0], [-40.0, 40.0]],
            damping: {modal: 0.02}}
excitation:
  synthetic: {pga: 300, duration: 8, dt: 0.01, seed: 3}
"""
VARIANTS = {
    "coulomb": "dampers:\n  - {name: c1, law: coulomb, mu: 0.2, gain: 40.0, L: [1.0, 0.0]}\n",
    "n_min": "dampers:\n  - {name: m1, law: mhf, mu: 0.2, gain: 20.0, n_min: 30.0, L: [1.0, 0.0]}\n",
    "brace_lag": "dampers:\n  - {name: b1, law: mhf, mu: 0.2, gain: 20.0, tau: 0.05, "
                 "brace_stiffness: 200.0, L: [-1.0, 1.0]}\n",
    "viscous": "dampers:\n  - {name: v1, law: mhf, mu: 0.2, gain: 20.0, L: [1.0, 0.0]}\n"
               "analysis: {linearization: viscous}\n",
    "causal": "dampers:\n  - {name: k1, law: mhf, mu: 0.2, gain: 20.0, L: [1.0, 0.0]}\n"
              "analysis: {linearization: causal}\n",
    "reduced_direct": "dampers:\n  - {name: r1, law: reid, mu: 0.2, gain: 20.0, L: [1.0, 0.0]}\n"
                      "analysis: {stepper: reduced, solver: direct, duration: 12}\n",
    "outputs": "dampers:\n  - {name: o1, law: mhf, mu: 0.2, gain: 20.0, L: [1.0, 0.0]}\n"
               "  - {name: o2, law: mhf, mu: 0.2, gain: 20.0, L: [-1.0, 1.0]}\n"
               "analysis: {outputs: {dofs: [2], dampers: [o2]}}\n",
}


@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_analysis_variants_equal_cli(variant, tmp_path):
    """The case's analysis settings (amplitude iteration, braces and lag, the viscous and
    causal linearizations, the reduced stepper, the direct solver, a duration, outputs)
    are followed as `mhf run` follows them."""
    case = tmp_path / "case.yaml"
    case.write_text(TWO_STOREY + VARIANTS[variant])
    s = run_cli(str(case), str(tmp_path / "out"))
    c = mhf.read_case(str(case))
    lin, nl = c.linear(), c.nonlinear()
    for key in ("displacement", "absolute_acceleration", "damper_deformation", "damper_force"):
        close(lin.peaks[key], s["linear"]["peaks"][key])
        close(nl.peaks[key], s["nonlinear"]["peaks"][key])
    assert lin.info["solver"] == s["linear"]["solver"]
    assert lin.info["linearization"] == s["linear"]["linearization"]
    close(lin.info["duration"], s["duration"])
    if "amplitude_iteration" in s["linear"]:
        ai, want = lin.info["amplitude_iteration"], s["linear"]["amplitude_iteration"]
        assert ai["iterations"] == want["iterations"] and ai["converged"] == want["converged"]
        close(ai["change"], want["change"], 1e-9)
    else:
        assert "amplitude_iteration" not in lin.info
    assert nl.info["steps"] == s["nonlinear"]["steps"]
    assert lin.info["warnings"] + nl.info["warnings"] == s["warnings"]
    if variant == "outputs":
        assert len(lin.peaks["displacement"]) == 1 and len(lin.peaks["damper_force"]) == 1
        assert np.all(np.isnan(lin.y[:, 0])) and np.isfinite(lin.y[:, 1]).all()


def test_free_vibration_equals_cli(tmp_path):
    """A free vibration (the output step from the stepper's choice) as `mhf run` gives it."""
    case = tmp_path / "fv.yaml"
    case.write_text("structure: {mass: [1.0, 1.0], stiffness: [[80.0, -40.0], [-40.0, 40.0]],\n"
                    "            damping: {modal: 0.02}}\n"
                    "dampers:\n  - {name: d1, law: mhf, mu: 0.2, gain: 30.0, L: [1.0, 0.0]}\n"
                    "initial: {displacement: [0.5, 1.0], velocity: [0.0, -2.0]}\n")
    s = run_cli(str(case), str(tmp_path / "out"))
    c = mhf.read_case(str(case))
    assert c.record is None and c.dt is None
    close(c.initial[0], [0.5, 1.0], 0)
    lin, nl = c.linear(), c.nonlinear()
    for key in ("displacement", "damper_force"):
        close(lin.peaks[key], s["linear"]["peaks"][key])
        close(nl.peaks[key], s["nonlinear"]["peaks"][key])
    close(lin.info["dt"], s["dt"])
    t, y, a, d, f = history_cols(str(tmp_path / "out" / "linear.csv"), 2, 1)
    close(lin.y, y)
    t, y, a, d, f = history_cols(str(tmp_path / "out" / "nonlinear.csv"), 2, 1)
    close(nl.y, y)
    close(nl.f, f)


def sdof(alpha, **kw):
    """MODEL.md 6.1: T = 1 s, unit mass, MHF damper with mu g = alpha m omega^2."""
    w = 2 * math.pi
    mu = 0.2
    return mhf.Case(np.array([1.0]), np.array([[w * w]]),
                    dampers=[mhf.Damper([1.0], mu=mu, gain=alpha * w * w / mu, name="d1")], **kw)


@pytest.mark.parametrize("alpha", [0.0, 0.05, 0.3, 0.5])
def test_frf_e13(alpha):
    """|Y omega^2| of the SDOF equals E13 (rounding of a 1x1 solve: 1e-13)."""
    w = 2 * math.pi
    f = np.array([0.01, 0.3, 0.9, 0.999, 1.0, 1.001, 1.7, 10.0])
    if alpha == 0.0:
        f = f[np.abs(f - 1.0) > 1e-9]  # undamped: singular at resonance
    c = sdof(alpha)
    H = c.frf(f)
    assert H.dtype == np.complex128 and H.shape == (f.size, 1)
    W = 2 * math.pi * f
    e13 = w * w / np.sqrt((w * w - W * W) ** 2 + (4 * alpha * w * w / math.pi) ** 2)
    close(np.abs(H[:, 0]) * w * w / e13, np.ones_like(f), 1e-13)
    Hd = c.frf(f, dampers=True)
    assert Hd.shape == (f.size, 2)
    close(Hd[:, 1], H[:, 0], 1e-15)  # L = [1]
    assert c.frf(0.5).shape == (1, 1)


def free_vibration_error(alpha, dt):
    c = sdof(alpha, y0=[1.0], v0=[0.0])
    r = c.nonlinear(dt=dt, duration=5.0)
    gamma = (1 - 2 * alpha) ** 2
    err = 0.0
    for k in range(1, 6):
        i = int(round(k / r.info["dt"]))
        assert abs(r.t[i] - k) < 1e-9
        err = max(err, abs(r.y[i, 0] / gamma ** k - 1))
    return err


@pytest.mark.parametrize("alpha", [0.05, 0.15, 0.3])
def test_free_vibration_e11(alpha):
    """Each period multiplies the peak by (1 - 2 alpha)^2 (E11), the period staying 1 s:
    the stepper's error at t = 1..5 s is at least second order (T/2000: below 1e-5)."""
    e1 = free_vibration_error(alpha, 1 / 1000)
    e2 = free_vibration_error(alpha, 1 / 2000)
    assert e2 < 1e-5
    assert e1 / e2 > 3.5, (e1, e2)  # at least second order (measured: 8 at these instants)


def test_describe_e8():
    """The ideal MHF law's describing function is j 4 mu g / pi (E8) at any W and amplitude."""
    k = mhf.describe("mhf", [0.5, 1.0, 3.0], [[0.1], [2.0]], mu=0.2, gain=98.1)
    assert k.shape == (2, 3) and k.dtype == np.complex128
    s = 4 * 0.2 * 98.1 / math.pi
    assert np.max(np.abs(k - 1j * s)) < 1e-8 * s  # describe.h: below 1e-8 of |k|
    c = mhf.describe("coulomb", 1.0, 2.0, mu=0.2, gain=10.0)
    assert abs(c - 1j * 4 * 0.2 * 10.0 / (math.pi * 2.0)) < 1e-8 * abs(c)


FRAME_K = np.array([
    [3223, -2334, 307.8, -31.6, 3, 1.7],
    [-2334, 3655, -1777, 262.8, -25.4, 2.7],
    [307.8, -1777, 2892, -1605, 222.6, -20.9],
    [-31.6, 262.8, -1605, 2454, -1263, 179.8],
    [3, -25.4, 222.6, -1263, 2045, -981.8],
    [1.7, 2.7, -20.9, 179.8, -981.8, 817.8]])


def frame_dampers(g):
    out = []
    for j in range(6):
        L = np.zeros(6)
        c = 0.734718 if j == 0 else 0.794406
        L[j] = c
        if j:
            L[j - 1] = -c
        out += [mhf.Damper(L, mu=0.2, gain=g, name="s%d%s" % (j + 1, ab)) for ab in "ab"]
    return out


def test_S_e9():
    """S of Case III is MODEL.md 6.2's matrix (given there to 4-5 digits)."""
    c = mhf.Case(np.full(6, 2.527), FRAME_K, zeta=0.005, dampers=frame_dampers(490.5))
    S = np.zeros((6, 6))
    for i in range(6):
        S[i, i] = 315.3
        if i:
            S[i, i - 1] = S[i - 1, i] = -157.65
    S[0, 0], S[5, 5] = 292.5, 157.65
    assert np.max(np.abs(c.S - S)) < 5e-3 * 315.3
    assert c.S.shape == (6, 6) and not c.S.flags.writeable


@need_records
def test_case_from_arrays_equals_file():
    """Case III built from arrays (and the record read by NumPy) equals case3.yaml."""
    rec = np.loadtxt(os.path.join(RECORDS, "elcentro_1940_s00e_caltech_m_s2.txt")) * 100.0
    c = mhf.Case(np.full(6, 2.527), FRAME_K, zeta=0.005, dampers=frame_dampers(490.5),
                 record=rec, dt=0.02, name="frame6-case3",
                 units={"force": "kN", "length": "cm", "time": "s"})
    f = mhf.read_case(case_path("frame6/case3.yaml"), records=[RECORDS])
    close(c.M, f.M, 0)
    close(c.K, f.K, 0)
    close(c.C, f.C, 1e-14)
    close(c.record, f.record, 1e-15)
    assert c.dt == f.dt and c.units == f.units and c.name == f.name
    close(c.periods, f.periods, 1e-14)
    for a, b in ((c.linear(), f.linear()), (c.nonlinear(), f.nonlinear())):
        close(a.y, b.y, 1e-10)
        close(a.f, b.f, 1e-10)


def test_records_env(tmp_path, monkeypatch):
    """MHF_RECORDS is searched after the records argument."""
    rec = tmp_path / "recs"
    rec.mkdir()
    (rec / "pulse.txt").write_text("0\n1\n-1\n0.5\n0\n")
    case = tmp_path / "c.yaml"
    case.write_text("structure: {mass: [1.0], stiffness: [[39.47841760435743]]}\n"
                    "excitation:\n  ground: {record: pulse.txt, dt: 0.01}\n")
    with pytest.raises(mhf.Error):
        mhf.read_case(str(case))
    monkeypatch.setenv("MHF_RECORDS", "/nonexistent:" + str(rec))
    c = mhf.read_case(str(case))
    close(c.record, [0, 1, -1, 0.5, 0], 0)
    assert c.dt == 0.01


def test_error_attributes(tmp_path):
    bad = os.path.join(SRC, "tests", "bad", "mass_nan.yaml")
    with pytest.raises(mhf.Error) as e:
        mhf.read_case(bad)
    ex = e.value
    assert isinstance(ex, ValueError) and not isinstance(ex, mhf.ComputeError)
    assert ex.code == -1 and ex.file == bad and ex.line == 3 and ex.column == 10
    assert "finite" in ex.message and str(ex).startswith(bad + ":3:10: ") and ex.exit_code == 2
    # the CLI says the same
    p = subprocess.run([MHF, "show", bad], capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.strip() == "mhf: " + str(ex)
    with pytest.raises(mhf.Error) as e:
        mhf.read_case(str(tmp_path / "missing.yaml"))
    assert e.value.code == -4 and e.value.line is None
    # a failure while computing: an overflow
    c = mhf.Case([1.0], [[39.5]], record=np.array([1e306, -1e306] * 50), dt=0.01)
    with pytest.raises(mhf.ComputeError) as e:
        c.linear()
    assert isinstance(e.value, RuntimeError) and isinstance(e.value, mhf.Error)
    assert e.value.code == -6 and e.value.file is None and "overflowed" in e.value.message
    assert e.value.exit_code == 1


BAD_CASES = [
    (dict(M=np.eye(2), K=np.eye(3)), "shape"),
    (dict(M=np.eye(2), K=np.array([[1.0, 2.0], [3.0, 4.0]])), "symmetric"),
    (dict(M=-np.eye(2), K=np.eye(2)), "positive definite"),
    (dict(M=np.eye(2), K=np.array([[1.0, np.nan], [np.nan, 1.0]])), "NaN"),
    (dict(M=np.eye(2), K=np.diag([np.inf, 1.0])), "infinite"),
    (dict(M=np.eye(2), K=np.eye(2) * (1 + 1j)), "real"),
    (dict(M=np.eye(2), K=[["a", "b"], ["c", "d"]]), "real"),
    (dict(M=np.eye(2), K=np.array([[object(), 1], [1, 1]], dtype=object)), "real"),
    (dict(M=np.eye(2), K=None), "None"),
    (dict(M=np.eye(2), K=np.ones((2, 2, 2))), "2-dimensional"),
    (dict(M=np.eye(2), K=np.eye(2), C=np.eye(3)), "shape"),
    (dict(M=np.eye(2), K=np.eye(2), record=np.ones(10)), "dt"),
    (dict(M=np.eye(2), K=np.eye(2), record=np.ones(10), dt=-1.0), "dt"),
    (dict(M=np.eye(2), K=np.eye(2), record=np.ones((10, 2)), dt=0.1), "1-dimensional"),
    (dict(M=np.eye(2), K=np.eye(2), record=[1.0, np.nan, 2.0], dt=0.1), "NaN"),
    (dict(M=np.eye(2), K=np.eye(2), dampers=[mhf.Damper([1.0], mu=0.1, gain=1.0)]), "entries"),
    (dict(M=np.eye(2), K=np.eye(2), dampers=[object()]), "not a damper"),
    (dict(M=np.eye(2), K=np.eye(2), dampers=5), "sequence"),
    (dict(M=np.eye(2), K=np.eye(2), direction=[1.0]), "entries"),
    (dict(M=np.eye(2), K=np.eye(2), y0=[1.0, 2.0, 3.0]), "entries"),
    (dict(M=np.eye(2), K=np.eye(2), units="kN"), "units"),
    (dict(M=np.eye(2), K=np.eye(2), C=np.eye(2), zeta=0.05), "zeta"),
    (dict(M=np.eye(2), K=np.eye(2), dampers=[mhf.Damper([1.0, 0.0], mu=-1.0, gain=1.0)]), "mu"),
    (dict(M=np.eye(2), K=np.eye(2), dampers=[mhf.Damper([0.0, 0.0], mu=0.1, gain=1.0)]), "zero"),
]


@pytest.mark.parametrize("kw,word", BAD_CASES)
def test_bad_arrays(kw, word):
    """Bad input is mhf.Error with a message that says what is wrong; never a crash."""
    with pytest.raises(mhf.Error) as e:
        mhf.Case(**kw)
    assert word in str(e.value), str(e.value)
    assert e.value.code == -1


def test_bad_damper_and_arguments():
    with pytest.raises(mhf.Error):
        mhf.Damper([1.0], law="magic", mu=0.1, gain=1.0)
    with pytest.raises(mhf.Error):
        mhf.Damper([1.0], law="mhf", gain=1.0)  # mu missing
    with pytest.raises(mhf.Error):
        mhf.Damper([[1.0, 2.0], [3.0, 4.0]], mu=0.1, gain=1.0)
    c = sdof(0.3)
    for call in (lambda: c.linear(linearization="magic"), lambda: c.linear(solver="fast"),
                 lambda: c.linear(duration=-1.0), lambda: c.linear(duration=float("nan")),
                 lambda: c.nonlinear(dt=0.0), lambda: c.frf([[1.0, 2.0]]),
                 lambda: c.frf([np.nan]), lambda: c.frf([1j]),
                 lambda: c.linear(outputs={"dofs": [7]}),
                 lambda: c.linear(outputs={"dampers": ["nope"]}),
                 lambda: c.linear(outputs={"dof": [1]}),
                 lambda: c.linear(outputs=[1]),
                 lambda: c.linear(outputs=["y9"]),
                 lambda: c.linear(outputs=["f_nope"]),
                 lambda: mhf.describe("mhf", [1.0, 2.0], [1.0, 2.0, 3.0], mu=0.2, gain=1.0),
                 lambda: mhf.describe("mhf", 1.0, -1.0, mu=0.2, gain=1.0),
                 lambda: mhf.describe("mhf", 1.0, 1.0, gain=1.0)):
        with pytest.raises(mhf.Error):
            call()


@need_records
@pytest.mark.parametrize("k", [1, 3])
def test_equals_show(k):
    """n, periods, M, K, C, S and the modal ratios are `mhf show --json`'s."""
    path = case_path("frame6/case%d.yaml" % k)
    p = subprocess.run([MHF, "show", path, "--records", RECORDS, "--json"], check=True,
                       capture_output=True, text=True)
    s = json.loads(p.stdout)
    c = mhf.read_case(path, records=[RECORDS])
    assert c.n == s["n"]
    for key in ("periods", "M", "K", "C", "S", "zeta_inherent", "zeta_equivalent",
                "alpha_modal"):
        close(getattr(c, key), s[key], 1e-13)


@pytest.mark.parametrize("rel", ["frame6/demo.yaml", "sdof/alpha_0.30.yaml"])
def test_frf_equals_cli(rel, tmp_path):
    """case.frf at `mhf frf`'s frequencies gives its abs_y, arg_y and abs_d columns."""
    if rel.startswith("sdof") and not HAVE_RECORDS:
        pytest.skip("the shared records are absent")
    subprocess.run([MHF, "frf", case_path(rel), "-o", str(tmp_path), "--records", RECORDS],
                   check=True, stdout=subprocess.DEVNULL)
    x = np.loadtxt(str(tmp_path / "frf.csv"), delimiter=",", skiprows=1, ndmin=2)
    c = mhf.read_case(case_path(rel), records=[RECORDS])
    n, nd = c.n, len(c.dampers)
    H = c.frf(x[:, 0], dampers=True)
    close(np.abs(H[:, :n]), x[:, 1:1 + 2 * n:2])
    close(np.angle(H[:, :n]), x[:, 2:2 + 2 * n:2], 1e-12)
    close(np.abs(H[:, n:]), x[:, 1 + 2 * n:1 + 2 * n + nd])


def test_case_attributes():
    c = mhf.Case([1.0, 2.0], [[3.0, -1.0], [-1.0, 1.0]], dampers=None, name="two",
                 units={"force": "N", "length": "m", "time": "s"}, direction=[1.0, 0.5])
    assert c.n == 2 and c.dampers == () and c.record is None and c.dt is None
    assert c.name == "two" and c.units == {"force": "N", "length": "m", "time": "s"}
    c2 = mhf.Case([1.0], [[1.0]], units=("kN", "cm", "s"))
    assert c2.units == {"force": "kN", "length": "cm", "time": "s"}
    close(c.M, np.diag([1.0, 2.0]), 0)
    close(c.direction, [1.0, 0.5], 0)
    close(c.C, np.zeros((2, 2)), 0)
    for a in (c.M, c.K, c.C, c.S, c.periods):
        with pytest.raises(ValueError):
            a[0] = 1.0  # read-only views: a case does not change
    w2 = np.linalg.eigvals(np.linalg.solve(np.diag([1.0, 2.0]), c.K)).real
    close(np.sort(c.periods), np.sort(2 * np.pi / np.sqrt(w2)), 1e-13)


def test_layouts_and_dtypes():
    """Non-contiguous, read-only, Fortran-ordered, integer and float32 inputs are converted."""
    K = np.array([[2.0, -1.0], [-1.0, 1.0]]) * 100
    ref = mhf.Case(np.eye(2), K, zeta=0.02, y0=[1.0, 0.0]).linear()
    big = np.zeros((4, 4))
    big[::2, ::2] = K  # a strided view
    ro = K.copy()
    ro.setflags(write=False)
    for Kx in (big[::2, ::2], ro, np.asfortranarray(K), K.astype(np.int64), K.astype(np.float32)):
        r = mhf.Case(np.eye(2, dtype=np.int32), Kx, zeta=0.02, y0=[1, 0]).linear()
        close(r.y, ref.y, 1e-15)
    rec = np.zeros(400)[::2]
    rec[:10] = 1.0
    c = mhf.Case(np.eye(2), K, zeta=0.02, record=rec, dt=0.01)
    close(c.record, np.ascontiguousarray(rec), 0)


def test_outputs_shared_memory():
    """Histories share the library's memory and outlive the case and the response."""
    c = sdof(0.3, y0=[1.0])
    r = c.linear(outputs={"dofs": [1], "dampers": []})
    y, y_copy = r.y, r.y.copy()
    assert not y.flags.owndata and y.flags.c_contiguous and y.dtype == np.float64
    assert r.peaks["damper_force"] == [] and np.all(np.isnan(r.f))
    r2 = c.linear(outputs=["y1"])  # column names, as `--outputs` lists them
    assert np.array_equal(r2.y, r.y) and r2.peaks == r.peaks
    r3 = c.linear(outputs=["f_d1"])
    assert np.all(np.isnan(r3.y)) and len(r3.peaks["damper_force"]) == 1
    del r, c
    gc.collect()
    junk = [np.ones(1000) for _ in range(100)]  # reuse of freed memory would show
    assert np.array_equal(y, y_copy)
    del junk


def test_docstrings():
    for obj in (mhf, mhf.Case, mhf.Case.linear, mhf.Case.nonlinear, mhf.Case.frf, mhf.Damper,
                mhf.Response, mhf.read_case, mhf.describe, mhf.Error, mhf.ComputeError):
        assert obj.__doc__ and len(obj.__doc__) > 40, obj
    assert "linearization" in mhf.Case.linear.__doc__


def test_no_growth():
    """Reference counts and memory do not grow over repeated calls (errors included)."""
    K = np.array([[2.0, -1.0], [-1.0, 1.0]]) * 100
    rec = np.sin(np.arange(500) * 0.1)
    d = mhf.Damper([1.0, 0.0], mu=0.2, gain=50.0)
    c = mhf.Case(np.eye(2), K, zeta=0.02, dampers=[d], record=rec, dt=0.01)
    f = np.linspace(0.1, 5, 20)

    def work():
        r = c.linear()
        r = c.nonlinear()
        c.frf(f, dampers=True)
        c.dampers, c.M, c.S, c.record, c.periods
        mhf.Case(np.eye(2), K, zeta=0.02, dampers=[d], record=rec, dt=0.01)
        try:
            mhf.Case(np.eye(2), K * np.nan)
        except mhf.Error:
            pass
        return r

    for _ in range(5):
        work()
    refs = [sys.getrefcount(x) for x in (c, K, rec, d, f)]
    gc.collect()
    tracemalloc.start()
    work()
    m0 = tracemalloc.get_traced_memory()[0]
    rss0 = rss_kb()
    for _ in range(300):
        work()
    gc.collect()
    m1 = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    rss1 = rss_kb()
    assert [sys.getrefcount(x) for x in (c, K, rec, d, f)] == refs
    assert m1 - m0 < 64 * 1024, "Python memory grew by %d bytes" % (m1 - m0)
    assert rss1 - rss0 < 8 * 1024, "RSS grew by %d kB" % (rss1 - rss0)


def rss_kb():
    with open("/proc/self/statm") as fp:
        return int(fp.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def long_case(g):
    """A two-storey frame under 60 s of a sine sweep, stepped at 1e-5 s (about 0.2 s a run)."""
    t = np.arange(6000) * 0.01
    rec = 100 * np.sin(2 * np.pi * (0.5 + 0.05 * t) * t)
    K = np.array([[2.0, -1.0], [-1.0, 1.0]]) * 400
    dmp = [mhf.Damper([1.0, 0.0], mu=0.2, gain=g), mhf.Damper([-1.0, 1.0], mu=0.2, gain=g)]
    return mhf.Case(np.eye(2), K, C=np.eye(2) * 0.1, dampers=dmp, record=rec, dt=0.01)


def test_gil_released_during_run():
    """While one thread steps, another runs Python: the GIL is not held in the loop."""
    c = long_case(50.0)
    c.nonlinear(dt=1e-5)
    stamps, done = [], threading.Event()

    def ticker():
        while not done.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.0005)

    th = threading.Thread(target=ticker)
    th.start()
    time.sleep(0.01)
    t0 = time.perf_counter()
    c.nonlinear(dt=1e-5)
    t1 = time.perf_counter()
    done.set()
    th.join()
    inside = [s for s in stamps if t0 < s < t1]
    # a held GIL lets the ticker in only at the switch interval's end (5 ms)
    # and then not before the call returns: at most one stamp inside
    assert len(inside) >= 10, (len(inside), t1 - t0)


def test_gil_two_threads():
    """Two threads running nonlinear responses of two cases: wall time against one.
    The contract is < 1.3x on two free cores; the bound here is 1.6x (the cores
    are shared with other jobs), the best of five trials; skipped, with the
    measurement, when the machine did not give this process two cores."""
    cases = [long_case(50.0), long_case(80.0)]
    for c in cases:
        c.nonlinear(dt=1e-5)
    best, cpu_ratio = math.inf, 0.0
    for _ in range(5):
        t = time.perf_counter()
        cases[0].nonlinear(dt=1e-5)
        one = time.perf_counter() - t
        cpu = [0.0, 0.0]

        def run(k):
            c0 = time.thread_time()
            cases[k].nonlinear(dt=1e-5)
            cpu[k] = time.thread_time() - c0

        th = [threading.Thread(target=run, args=(k,)) for k in range(2)]
        t = time.perf_counter()
        for x in th:
            x.start()
        for x in th:
            x.join()
        two = time.perf_counter() - t
        if two / one < best:
            best, cpu_ratio = two / one, sum(cpu) / two
        if best < 1.3:
            break
    print("two threads / one: %.3f (CPU seconds per wall second: %.2f)" % (best, cpu_ratio))
    if best >= 1.6 and cpu_ratio < 1.7:
        pytest.skip("the machine is busy: two threads got %.2f cores (ratio %.2f)"
                    % (cpu_ratio, best))
    assert best < 1.6


@need_records
def test_gain_sweep_example(tmp_path):
    """examples/python/gain_sweep.py: its g = 0 and g = 490.5 rows are Cases I and III."""
    script = os.path.join(SRC, "examples", "python", "gain_sweep.py")
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(mhf.__file__)))
    subprocess.run([sys.executable, script, "--records", RECORDS, "--gains", "0,490.5",
                    "-o", str(tmp_path), "--no-plot"], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    rows = np.loadtxt(str(tmp_path / "gain_sweep.csv"), delimiter=",", skiprows=1)
    for row, k in zip(rows, (1, 3)):
        c = mhf.read_case(case_path("frame6/case%d.yaml" % k), records=[RECORDS])
        lin, nl = c.linear(), c.nonlinear()
        drift = lambda r: np.max(np.abs(np.diff(np.hstack([np.zeros((r.y.shape[0], 1)), r.y]),
                                                axis=1)))
        close(row[1:], [drift(lin), drift(nl), max(lin.peaks["damper_force"]),
                        max(nl.peaks["damper_force"])], 1e-10)
