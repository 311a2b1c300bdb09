"""mhf: structures with modulated-homogeneous-friction (MHF) dampers, from Python.

The equivalent linear system (E9-E10 of MODEL.md: the hysteretic matrix
S = (4/pi) sum mu_i g_i L_i^T L_i, solved through the FFT) and the nonlinear
stick-slip time-stepper (E1-E7) of libmhf, with NumPy arrays in and out.
The results are those of the ``mhf`` command line tool: ``case.linear()``
and ``case.nonlinear()`` give what ``mhf run`` writes into summary.json,
linear.csv and nonlinear.csv.

    >>> import mhf
    >>> case = mhf.read_case("cases/frame6/case3.yaml", records=["../shared/data/records"])
    >>> lin, nl = case.linear(), case.nonlinear()
    >>> lin.peaks["displacement"][5], nl.peaks["displacement"][5]

Contents: read_case, Case, Damper, Response, describe, Error, ComputeError;
suite, spectrum, design, rvt and compare, which run the package's own mhf
executable and return the JSON document it writes as a dict.
Every solve and time-stepping loop runs with the GIL released, and cases and
responses are independent objects (no global state): threads may run cases
side by side. Arrays are float64 (complex128 for frequency responses);
inputs of other real dtypes or layouts are converted, complex, text or
non-finite inputs are refused with mhf.Error. See docs/python.md.
"""

import os as _os

import numpy as _np

from . import _cli, _mhf
from ._mhf import ComputeError, Error

__all__ = ["read_case", "Case", "Damper", "Response", "describe", "Error", "ComputeError",
           "suite", "spectrum", "design", "rvt", "compare", "executable"]
__version__ = _mhf.__version__

_LAWS = ("mhf", "reid", "coulomb", "viscous", "off")


def _error(message):
    """An mhf.Error for bad input found here (code -1, MHF_EINPUT; no file)."""
    e = Error(message)
    e.code, e.status, e.message, e.exit_code = -1, "invalid input", message, 2
    e.file = e.line = e.column = None
    return e


class Damper:
    """Damper(L, law="mhf", mu=None, gain=None, count=1, tau=0.0,
    brace_stiffness=None, n_min=0.0, name=None)

    One damper (MODEL.md 2): deformation delta = L y (L has n entries).

    law: "mhf" (N = g |P[delta]|, E3-E5), "reid" (N = e |delta|), "coulomb"
    (N constant), "viscous" (f = c delta'), "off".
    mu: friction coefficient (needed for mhf, reid and coulomb).
    gain: g (mhf), e (reid), N (coulomb) or c (viscous); needed unless off.
    count: identical devices in parallel (a whole number >= 1).
    tau: actuator time constant (E6), 0 = none.
    brace_stiffness: connector stiffness k_b per device (E7); None = rigid.
    n_min: floor of the contact force.
    name: used for the columns d_<name>, f_<name> (default d1, d2, ...).

    A plain record of parameters: checked here for types, and by the
    library (mhf_model_validate) when a Case is made of it.
    """

    __slots__ = ("L", "law", "mu", "gain", "count", "tau", "brace_stiffness", "n_min", "name")

    def __init__(self, L, law="mhf", mu=None, gain=None, count=1, tau=0.0,
                 brace_stiffness=None, n_min=0.0, name=None):
        if law not in _LAWS:
            raise _error("damper law must be one of %s, not %r" % (", ".join(_LAWS), law))
        if mu is None and law in ("mhf", "reid", "coulomb"):
            raise _error("damper %s: mu is needed for law %s" % (name or "", law))
        if gain is None and law != "off":
            raise _error("damper %s: gain is needed for law %s" % (name or "", law))
        if name is not None and not isinstance(name, str):
            raise _error("damper name must be a text, not %r" % (name,))
        try:
            L = _np.array(L, dtype=_np.float64, ndmin=1)
        except (TypeError, ValueError) as e:
            raise _error("damper %s: L must be an array of real numbers (%s)" % (name or "", e))
        if L.ndim != 1:
            raise _error("damper %s: L must be one row (n entries)" % (name or ""))
        L.setflags(write=False)
        self.L, self.law, self.name = L, law, name
        self.mu, self.gain, self.count, self.tau = mu, gain, count, tau
        self.brace_stiffness, self.n_min = brace_stiffness, n_min

    def __repr__(self):
        return "Damper(L=%r, law=%r, mu=%r, gain=%r, count=%r, tau=%r, brace_stiffness=%r, " \
               "n_min=%r, name=%r)" % (self.L.tolist(), self.law, self.mu, self.gain, self.count,
                                       self.tau, self.brace_stiffness, self.n_min, self.name)


class Response:
    """A time response on a uniform grid (what linear.csv / nonlinear.csv hold).

    t: (nt,) times k dt.
    y: (nt, n) relative displacements; a: (nt, n) absolute accelerations.
    d: (nt, nd) damper deformations L_i y; f: (nt, nd) damper forces (all
       `count` devices; the equivalent linear force j sgn(W) s Delta of the
       linear response).
    y, a, d, f share the memory of the library's history (no copy).
    Columns that were not requested (outputs=...) are NaN.
    peaks: dict with the keys of summary.json's peaks ("displacement",
       "absolute_acceleration", "damper_deformation", "damper_force"): lists
       of the maxima of |x(t)| of the continuous response, over the outputs.
    info: dict. Linear: linearization, solver ("direct" or "modal", with
       modal_form, modal_verified_rel, modal_basis), nfft, pad_s,
       padding_energy_fraction, duration, dt, warnings, and
       amplitude_iteration for coulomb / n_min dampers. Nonlinear: solver
       ("stepper"), stepper ("full" or "reduced"), dt_step, steps,
       energy_balance_error, stick_fraction, energy_dissipated, energy,
       duration, dt, warnings.
    """

    __slots__ = ("t", "y", "a", "d", "f", "peaks", "info")

    def __init__(self, t, y, a, d, f, peaks, info):
        self.t, self.y, self.a, self.d, self.f = t, y, a, d, f
        self.peaks, self.info = peaks, info

    def __repr__(self):
        return "<mhf.Response nt=%d n=%d nd=%d solver=%s>" % (
            self.y.shape[0], self.y.shape[1], self.d.shape[1], self.info.get("solver"))


class Case(_mhf._Case):
    """Case(M, K, C=None, dampers=(), record=None, dt=None, direction=None,
    name=None, units=None, zeta=None, y0=None, v0=None)

    A structure with dampers and its excitation (MODEL.md E1), from arrays.

    M: (n, n) mass matrix, or (n,) lumped masses. K: (n, n) stiffness.
    C: (n, n) inherent damping (default none); or zeta: classical damping
       ratio(s), a number or n of them (C = M Phi diag(2 zeta w) Phi^T M).
    dampers: a sequence of mhf.Damper.
    record: (npts,) ground acceleration samples in case units, with dt its
       sample step (piecewise linear between samples, zero after the last).
    direction: influence vector r (default all ones).
    name, units: the case's name and {"force", "length", "time"} labels.
    y0, v0: initial displacement and velocity (free vibration without a
       record).
    Matrices are copied into the case (any real dtype and layout); the
    model is checked (symmetry, M positive definite, finite entries, damper
    parameters) and mhf.Error says what is wrong. A case does not change
    after it is made, so threads may share it.

    Attributes: n, M, K, C, S (E9 as `mhf show` reports it), periods,
    zeta_inherent, zeta_equivalent, alpha_modal (E14), direction, dampers,
    record, dt, name, units, path, initial. The arrays are read-only views
    of the case's memory.
    """

    # _source: (cwd, path, record folders) of a case read from a file, for
    # the functions that run the mhf executable on it (design, rvt)
    __slots__ = ("_source",)

    def __new__(cls, M, K, C=None, dampers=(), record=None, dt=None, direction=None, name=None,
                units=None, zeta=None, y0=None, v0=None):
        if isinstance(units, (list, tuple)):
            if len(units) != 3:
                raise _error("units: a dict {'force', 'length', 'time'} or three texts")
            units = dict(zip(("force", "length", "time"), units))
        return super().__new__(cls, M, K, C, dampers, record, dt, direction, name, units, zeta,
                               y0, v0)

    @property
    def dampers(self):
        """The dampers, as a tuple of mhf.Damper (copies of the parameters)."""
        return tuple(Damper(**kw) for kw in self._damper_dicts())

    def linear(self, linearization=None, solver=None, duration=None, outputs=None):
        """linear(linearization=None, solver=None, duration=None, outputs=None) -> Response

        The equivalent linear response through the FFT (E10), exactly as
        `mhf run --method linear` computes it.

        linearization: "hysteretic" (E10), "viscous" (modal strain energy)
           or "causal"; None = the case's analysis.linearization
           (hysteretic unless the case file says otherwise).
        solver: "auto", "direct" or "modal"; None = analysis.solver (auto).
        duration: seconds of response; None = the case's analysis.duration,
           else the default of `mhf run` (the record plus the decay of the
           slowest mode).
        outputs: None (the case's analysis.outputs, else every DOF and
           damper), {"dofs": [1-based numbers], "dampers": [names]}, or a
           list of column names ["y6", "f_s1a"] (the DOF or damper of each).
        Coulomb and n_min dampers are linearized by the amplitude iteration
        (info["amplitude_iteration"]). The GIL is released while solving.
        Raises mhf.Error (bad input) or mhf.ComputeError.
        """
        return Response(*self._linear(linearization, solver, duration,
                                      self._outputs(outputs)))

    def _outputs(self, outputs):
        """A list of column names (y6, a6, d_s1a, f_s1a, or a damper's name) as the dict
        {"dofs", "dampers"} of analysis.outputs; a dict or None as it is."""
        if outputs is None or isinstance(outputs, dict):
            return outputs
        if isinstance(outputs, str):
            outputs = outputs.split(",")
        names = [d["name"] for d in self._damper_dicts()]
        dofs, dmps = [], []
        for o in outputs:
            if not isinstance(o, str):
                raise _error("outputs: column names (y6, a6, d_s1a, f_s1a), not %r" % (o,))
            if o[:1] in "ya" and o[1:].isdigit():
                dofs.append(int(o[1:]))
            elif o[:2] in ("d_", "f_") and o[2:] in names:
                dmps.append(o[2:])
            elif o in names:
                dmps.append(o)
            else:
                raise _error("outputs: no column %r (y1..y%d, a1..a%d, d_<name>, f_<name>)"
                             % (o, self.n, self.n))
        return {"dofs": dofs, "dampers": dmps}

    def nonlinear(self, dt=None, duration=None):
        """nonlinear(dt=None, duration=None) -> Response

        The nonlinear time-stepper (E1-E7: set-valued stick-slip friction,
        actuator lag, braces), as `mhf run --method nonlinear` runs it.

        dt: integration step; None = the case's analysis.dt, else automatic
           (a sub-multiple of the record step below T_min / 100).
        duration: as in linear().
        info has dt_step, steps, energy_balance_error, stick_fraction (per
        damper), energy_dissipated and the energy terms. The GIL is released
        while stepping. Raises mhf.Error or mhf.ComputeError.
        """
        return Response(*self._nonlinear(dt, duration))

    def frf(self, freq_hz, dampers=False, linearization=None, solver=None):
        """frf(freq_hz, dampers=False, linearization=None, solver=None) -> ndarray

        Frequency response of the equivalent linear system (E10): relative
        displacement per unit ground acceleration, complex128 of shape
        (nf, n) for nf frequencies in Hz (a number gives nf = 1); with
        dampers=True the deformations L_j Y are appended, shape (nf, n + nd).
        For a SDOF |Y| omega^2 is E13. As `mhf frf` (its abs_y and arg_y are
        abs() and angle() of these). linearization, solver: as in linear().
        """
        return self._frf(freq_hz, dampers, linearization, solver)

    def __repr__(self):
        return "<mhf.Case %r n=%d dampers=%d record=%s>" % (
            self.name, self.n, len(self._damper_dicts()),
            "none" if self.record is None else "%d samples" % self.record.shape[0])


def read_case(path, records=None):
    """read_case(path, records=None) -> Case

    Read a YAML case file (docs/case-format.md). Records are found relative
    to the case file, then in each folder of `records` (a list, like
    `mhf run --records`), then in each folder of the MHF_RECORDS environment
    variable (colon-separated). Errors raise mhf.Error with file, line and
    column.
    """
    if records is None:
        records = []
    elif isinstance(records, (str, bytes, _os.PathLike)):
        records = [records]
    dirs = [_os.fspath(d) for d in records]
    env = _os.environ.get("MHF_RECORDS", "")
    dirs += [d for d in env.split(":") if d]
    case = Case._read(_os.fspath(path), dirs)
    case._source = (_os.getcwd(), _os.fspath(path), [_os.fspath(d) for d in records])
    return case


def describe(law, freq_hz, amplitude, mu=None, gain=None, tau=0.0, brace_stiffness=None,
             n_min=0.0, count=1):
    """describe(law, freq_hz, amplitude, mu=None, gain=None, tau=0.0,
    brace_stiffness=None, n_min=0.0, count=1) -> ndarray (complex)

    The describing function k = k' + j k'' of one damper (mhf/describe.h):
    the element driven by delta = amplitude sin(2 pi freq_hz t) until
    periodic, the first harmonic of its force per unit amplitude. For the
    ideal MHF law it is j 4 mu g / pi (E8) at every frequency and amplitude.
    freq_hz and amplitude broadcast against each other; the result has
    their broadcast shape (as `mhf element LAW --describe`).
    """
    try:
        f, a = _np.broadcast_arrays(_np.asarray(freq_hz, dtype=_np.float64),
                                    _np.asarray(amplitude, dtype=_np.float64))
    except (TypeError, ValueError) as e:
        raise _error("describe: freq_hz and amplitude must be real numbers of broadcastable "
                    "shapes (%s)" % e)
    k = _mhf._describe(law, _np.ravel(f), _np.ravel(a), mu, gain, tau, brace_stiffness, n_min,
                       count)
    return k.reshape(f.shape)


# ---- the CLI's documents: suite, spectrum, design, rvt, compare ------------
# These run the mhf executable of this package (mhf.executable()) into a
# temporary folder and return the JSON it writes, so that the dicts are the
# CLI's documents by construction (docs/python.md says why).


def executable():
    """executable() -> str

    The mhf executable that suite, spectrum, design, rvt and compare run:
    build/mhf of the build tree this package was built in, or PREFIX/bin/mhf
    of an installed package (relative to the package, then the configured
    prefix). Raises mhf.ComputeError when it is missing.
    """
    return _cli.executable()


def _file_arg(path, what):
    if isinstance(path, Case):
        raise _cli.bad("%s: a file name, not an mhf.Case" % what)
    try:
        p = _os.fsdecode(_os.fspath(path))
    except TypeError:
        raise _cli.bad("%s: a file name (str or os.PathLike), not %r" % (what, path))
    if not p:
        raise _cli.bad("%s: an empty file name" % what)
    return "./" + p if p.startswith("-") else p


def _case_args(case, records):
    """The CASE argument and --records of a case given as a path or as an
    mhf.Case read from a file (its file, and the folders it was read with)."""
    if not isinstance(case, Case):
        return [_file_arg(case, "case")] + _cli.records_args(records)
    src = getattr(case, "_source", None)
    if src is None:
        raise _cli.bad("this mhf.Case was built from arrays and has no case file: mhf design "
                       "and mhf rvt read one (write it as YAML, docs/case-format.md, and pass "
                       "its path or mhf.read_case(path))")
    cwd, path, dirs = src
    if _os.getcwd() != cwd:  # the file and folders as they were found when it was read
        path = _os.path.join(cwd, path)
        dirs = [_os.path.join(cwd, d) for d in dirs]
    return [_file_arg(path, "case")] + _cli.records_args(dirs) + _cli.records_args(records)


def suite(path, method="both", jobs=None, *, records=None, output=None, resume=False,
          histories=False):
    """suite(path, method="both", jobs=None, *, records=None, output=None,
    resume=False, histories=False) -> dict

    `mhf suite PATH`: the suite file's case under each of its records and
    intensities (docs/suites.md); returns suite.json as a dict (keys suite,
    case, n, dampers, units, methods, intensities, runs, statistics,
    accuracy, criteria, failed, warnings).

    method: "linear", "nonlinear" or "both" (--method). jobs: worker threads
    (--jobs; None = the CLI's default, the number of cores). records: a
    folder or a list of folders searched for record files (--records; then
    MHF_RECORDS). output: a folder to keep every file the CLI writes
    (suite.csv, criteria.csv, runs/; with resume=True, --resume reuses its
    finished runs; histories=True, --histories); None = a temporary folder,
    removed.
    A suite whose runs partly failed (a missing record, a run that did not
    converge: the CLI's exit status 1) returns its dict, the failed runs
    listed in d["failed"] ({"record", "intensity", "method", "error"}); a
    bad suite file raises mhf.Error with file, line and column.
    """
    args = [_file_arg(path, "suite"), "--method", str(method)] + _cli.records_args(records)
    if jobs is not None:
        args += ["--jobs", _cli.whole("jobs", jobs, 1, 1024)]
    if resume:
        args.append("--resume")
    if histories:
        args.append("--histories")
    return _cli.run("suite", args, "suite.json", output, partial_ok=True)


def spectrum(path, *, records=None, jobs=None, output=None):
    """spectrum(path, *, records=None, jobs=None, output=None) -> dict

    `mhf spectrum PATH`: response spectra of the friction-damped oscillator
    over the SPEC file's periods and parameters (docs/design.md); returns
    spectrum.json as a dict. records, output: as in mhf.suite (output keeps
    spectrum.csv). jobs: threads (--jobs). Errors raise mhf.Error (bad
    input, with file, line and column) or mhf.ComputeError.
    """
    args = [_file_arg(path, "spectrum")] + _cli.records_args(records)
    if jobs is not None:
        args += ["--jobs", _cli.whole("jobs", jobs, 1, 256)]
    return _cli.run("spectrum", args, "spectrum.json", output)


def _target_arg(target):
    if isinstance(target, str):
        return target
    if isinstance(target, (tuple, list)) and len(target) == 2 and isinstance(target[0], str):
        return "%s=%s" % (target[0], _cli.number("target value", target[1]))
    raise _cli.bad("design: target is \"KEY=VALUE\" or a (key, value) pair, not %r" % (target,))


def _list_arg(name, v, sep):
    if isinstance(v, str):
        return v
    try:
        return sep.join(_cli.number(name, x) if not isinstance(x, int) or isinstance(x, bool)
                        else str(x) for x in v)
    except TypeError:
        raise _cli.bad("design: %s is a text or a sequence of numbers, not %r" % (name, v))


def design(case, target, *, distribution=None, method=None, storey_heights=None, sweep=None,
           suite=None, records=None, output=None):
    """design(case, target, *, distribution=None, method=None,
    storey_heights=None, sweep=None, suite=None, records=None, output=None)
    -> dict

    `mhf design CASE --target KEY=VALUE`: the smallest factor on the gains
    of the case's MHF dampers that meets the target (docs/design.md);
    returns design.json as a dict (target, method, distribution, scale,
    gains, achieved, feasible, reachable, evaluations).

    case: a case file's path, or an mhf.Case read by mhf.read_case (its file
       is used, with the record folders it was read with; a Case built from
       arrays has no file and is refused).
    target: "drift=0.005", or a pair ("y6", 8.0).
    distribution: "as-given", "uniform" or "stiffness"; method: "linear" or
       "nonlinear"; storey_heights: n heights (a sequence, or "H1,H2,...");
       sweep: (from, to, count) or "F:T:N" (design_sweep.csv, kept only with
       output); suite: a suite file (--suite); None = the CLI's default.
    records, output: as in mhf.suite (output keeps design.yaml, the case
       with the designed gains).
    An unreachable target returns the dict with "feasible": false (the CLI
    writes it and exits with 1); bad input raises mhf.Error.
    """
    args = _case_args(case, records) + ["--target", _target_arg(target)]
    if distribution is not None:
        args += ["--distribution", str(distribution)]
    if method is not None:
        args += ["--method", str(method)]
    if storey_heights is not None:
        args += ["--storey-heights", _list_arg("storey_heights", storey_heights, ",")]
    if sweep is not None:
        args += ["--sweep", _list_arg("sweep", sweep, ":")]
    if suite is not None:
        args += ["--suite", _file_arg(suite, "suite")]
    return _cli.run("design", args, "design.json", output, partial_ok=True)


def rvt(case, *, peak_factor=None, check=None, jobs=None, records=None, output=None):
    """rvt(case, *, peak_factor=None, check=None, jobs=None, records=None,
    output=None) -> dict

    `mhf rvt CASE`: RMS responses and expected peaks of the equivalent
    linear system under the stationary ground motion of the case's
    excitation.psd (docs/stochastic.md); returns rvt.json as a dict (case,
    psd, linearization, peak_factor_method, duration, responses,
    quadrature, warnings, and check with check=N).

    case: a path or an mhf.Case read from a file (as in mhf.design).
    peak_factor: "der-kiureghian" (the CLI's default), "vanmarcke" or
       "davenport". check: N Monte Carlo motions (--check N) through the
       linear and nonlinear analyses. jobs: threads for the check.
    records, output: as in mhf.suite (output keeps rvt.csv, the PSDs).
    """
    args = _case_args(case, records)
    if peak_factor is not None:
        args += ["--peak-factor", str(peak_factor)]
    if check is not None:
        args += ["--check", _cli.whole("check", check, 1, 1000000)]
    if jobs is not None:
        args += ["--jobs", _cli.whole("jobs", jobs, 1, 1024)]
    return _cli.run("rvt", args, "rvt.json", output)


def compare(run_dir, other, *, format=None, columns=None, time_column=None, scale=None,
            source=None, output=None):
    """compare(run_dir, other, *, format=None, columns=None, time_column=None,
    scale=None, source=None, output=None) -> dict

    `mhf compare RUN_DIR OTHER`: an mhf run's history (RUN_DIR/linear.csv,
    or nonlinear.csv with source="nonlinear") against a history from
    another program (docs/compare.md); returns comparison.json as a dict
    (run, other, source, overlap, columns). RUN_DIR is left untouched: the
    document goes to a temporary folder, or to `output`.

    format: "auto", "csv" or "opensees". columns: {"y1": 2, "y6": 7} or
    "y1=2,y6=7" (mhf names to OTHER's 1-based columns or header names).
    time_column: a column number or name, or "none". scale: multiplies
    OTHER's values. Bad files raise mhf.Error with file, line and column.
    """
    args = [_file_arg(run_dir, "run_dir"), _file_arg(other, "other")]
    if format is not None:
        args += ["--format", str(format)]
    if columns is not None:
        if isinstance(columns, dict):
            columns = ",".join("%s=%s" % (k, v) for k, v in columns.items())
        args += ["--columns", str(columns)]
    if time_column is not None:
        args += ["--time-column", str(time_column)]
    if scale is not None:
        args += ["--scale", _cli.number("scale", scale)]
    if source is not None:
        args += ["--source", str(source)]
    return _cli.run("compare", args, "comparison.json", output)
