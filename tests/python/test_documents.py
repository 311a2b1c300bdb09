"""mhf.suite, mhf.spectrum, mhf.design, mhf.rvt and mhf.compare (docs/python.md):
each returns the JSON document the CLI writes, so each test runs the CLI
($MHF, the build's mhf) on the same inputs and asserts the dicts are equal;
errors must carry the CLI's file, line and column and map to mhf.Error
(exit status 2) or mhf.ComputeError (1). Synthetic motions only: no shared
records needed. Run by ctest (python.pytest) with the environment of
test_mhf.py.
"""
import json
import os
import subprocess
import warnings

import pytest

import mhf

SRC = os.environ.get("SRC", os.path.join(os.path.dirname(__file__), "..", ".."))
MHF = os.environ.get("MHF", os.path.join(SRC, "build", "mhf"))
CASE3 = os.path.join(SRC, "cases", "frame6", "case3.yaml")
DEMO = os.path.join(SRC, "cases", "frame6", "demo.yaml")
KT = os.path.join(SRC, "cases", "stochastic", "frame6_kt.yaml")


def cli(command, args, out, document):
    """Run `mhf COMMAND ARGS -o OUT`: (exit status, stderr, the document or None)."""
    p = subprocess.run([MHF, command] + [os.fspath(a) for a in args] + ["-o", os.fspath(out)],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    path = os.path.join(out, document)
    doc = None
    if os.path.isfile(path):
        with open(path) as f:
            doc = json.load(f)
    return p.returncode, p.stderr, doc


def cli_error_line(stderr):
    """The CLI's error: its last 'mhf: ' line that is not a warning, without 'mhf: '."""
    lines = [ln for ln in stderr.splitlines()
             if ln.startswith("mhf: ") and not ln.startswith("mhf: warning: ")]
    return lines[-1][5:]


def write(path, text):
    path.write_text(text)
    return path


def small_suite(tmp_path, extra_record=""):
    """Case III under two short Kanai-Tajimi motions (and extra_record)."""
    return write(tmp_path / "small.yaml", """\
name: small
case: %s
records:
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 4, dt: 0.01, seed: 1}}
  - {synthetic: {model: kanai-tajimi, pga: 300, duration: 4, dt: 0.01, seed: 2}}
%sintensities: [0.5, 1.0]
baseline: uncontrolled
criteria:
  storey_heights: [400, 400, 400, 400, 400, 400]
  gravity: 981.0
""" % (CASE3, extra_record))


def test_executable_is_the_builds():
    assert os.path.realpath(mhf.executable()) == os.path.realpath(MHF)


@pytest.mark.parametrize("method,jobs", [("both", 1), ("linear", 2), ("nonlinear", None)])
def test_suite_equals_cli(tmp_path, method, jobs):
    s = small_suite(tmp_path)
    args = [s, "--method", method] + (["--jobs", str(jobs)] if jobs else [])
    rc, _, doc = cli("suite", args, tmp_path / "cli", "suite.json")
    assert rc == 0 and doc is not None
    d = mhf.suite(s, method=method, jobs=jobs)
    assert d == doc
    assert d["failed"] == [] and d["intensities"] == [0.5, 1]
    assert len(d["runs"]) == 2 * 2 * (1 + (2 if method == "both" else 1))
    assert "J1" in d["criteria"][method if method != "both" else "linear"]


def test_suite_output_kept(tmp_path):
    s = small_suite(tmp_path)
    out = tmp_path / "kept"
    d = mhf.suite(s, method="linear", jobs=1, output=out, histories=True)
    with open(out / "suite.json") as f:
        assert json.load(f) == d
    assert (out / "suite.csv").is_file() and (out / "runs").is_dir()
    # --resume reuses the finished runs: the same document
    assert mhf.suite(s, method="linear", jobs=1, output=out, resume=True) == d


def test_suite_missing_record_returns_failed(tmp_path):
    s = small_suite(tmp_path, "  - {record: nosuch.AT2, format: single, dt: 0.02}\n")
    rc, _, doc = cli("suite", [s, "--jobs", "1"], tmp_path / "cli", "suite.json")
    assert rc == 1 and doc is not None
    with pytest.warns(RuntimeWarning, match="runs failed"):
        d = mhf.suite(s, jobs=1)
    assert d == doc
    failed = d["failed"]
    # the record's runs at both intensities, for the baseline and both methods
    assert len(failed) == 2 * 3
    assert {f["record"] for f in failed} == {"nosuch"}
    assert {f["method"] for f in failed} == {"baseline", "linear", "nonlinear"}
    assert all("nosuch.AT2" in f["error"] and "not found" in f["error"] for f in failed)
    # the other records ran
    assert sum(r["status"] == "ok" for r in d["runs"]) == 2 * 2 * 3


def test_suite_bad_file_raises_with_location(tmp_path):
    s = write(tmp_path / "bad.yaml", "name: bad\ncase: %s\nrecords: []\n" % CASE3)
    rc, err, doc = cli("suite", [s], tmp_path / "cli", "suite.json")
    assert rc == 2 and doc is None
    with pytest.raises(mhf.Error) as ei:
        mhf.suite(s)
    e = ei.value
    assert isinstance(e, ValueError) and not isinstance(e, mhf.ComputeError)
    assert (e.file, e.line, e.column) == (str(s), 3, 1)
    assert e.exit_code == 2 and e.code == -1
    assert str(e) == cli_error_line(err)
    assert e.message == "records: the suite has no records"


def test_suite_bad_keyword(tmp_path):
    s = small_suite(tmp_path)
    with pytest.raises(mhf.Error, match="unknown method"):
        mhf.suite(s, method="fast")
    with pytest.raises(mhf.Error, match="jobs"):
        mhf.suite(s, jobs=0)
    with pytest.raises(mhf.Error):
        mhf.suite(s, jobs="2")
    with pytest.raises(mhf.Error, match="cannot open") as ei:
        mhf.suite(tmp_path / "nosuch.yaml")
    assert ei.value.file == str(tmp_path / "nosuch.yaml") and ei.value.line is None


SPEC = """\
name: sp
units: {force: kN, length: cm, time: s}
excitation:
  synthetic: {model: kanai-tajimi, pga: 350.0, duration: 5.0, dt: 0.01, seed: 7}
spectrum:
  periods: {from: 0.2, to: 2.0, count: 4}
  damping: 0.05
  law: %s
  alpha: [0, 0.15]
  method: both
"""


@pytest.mark.parametrize("jobs", [None, 2])
def test_spectrum_equals_cli(tmp_path, jobs):
    s = write(tmp_path / "sp.yaml", SPEC % "mhf")
    rc, err, doc = cli("spectrum", [s] + (["--jobs", str(jobs)] if jobs else []),
                       tmp_path / "cli", "spectrum.json")
    assert rc == 0 and doc is not None
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        d = mhf.spectrum(s, jobs=jobs)
    assert d == doc
    assert d["spectrum"]["grid"][0] == 0.2 and len(d["spectrum"]["grid"]) == 4
    # the CLI's warnings, one RuntimeWarning each
    cli_warn = [ln[len("mhf: warning: "):] for ln in err.splitlines()
                if ln.startswith("mhf: warning: ")]
    got = [str(x.message) for x in w if issubclass(x.category, RuntimeWarning)]
    assert got == cli_warn


def test_spectrum_error_location(tmp_path):
    s = write(tmp_path / "sp.yaml", SPEC % "mhff")
    rc, err, _ = cli("spectrum", [s], tmp_path / "cli", "spectrum.json")
    assert rc == 2
    with pytest.raises(mhf.Error) as ei:
        mhf.spectrum(s)
    e = ei.value
    assert str(e) == cli_error_line(err)
    assert (e.file, e.line) == (str(s), 8) and e.column >= 1


@pytest.mark.parametrize("peak_factor", [None, "vanmarcke", "davenport"])
def test_rvt_equals_cli(tmp_path, peak_factor):
    args = [KT] + (["--peak-factor", peak_factor] if peak_factor else [])
    rc, _, doc = cli("rvt", args, tmp_path / "cli", "rvt.json")
    assert rc == 0 and doc is not None
    assert mhf.rvt(KT, peak_factor=peak_factor) == doc
    # an mhf.Case read from the file: the same document
    assert mhf.rvt(mhf.read_case(KT), peak_factor=peak_factor) == doc


def test_rvt_check_equals_cli(tmp_path):
    rc, _, doc = cli("rvt", [KT, "--check", "2", "--jobs", "2"], tmp_path / "cli", "rvt.json")
    assert rc == 0 and "check" in doc
    assert mhf.rvt(KT, check=2, jobs=2) == doc


def test_rvt_errors(tmp_path):
    # a case without excitation.psd: the CLI's message, its location
    rc, err, _ = cli("rvt", [DEMO], tmp_path / "cli", "rvt.json")
    assert rc == 2
    with pytest.raises(mhf.Error) as ei:
        mhf.rvt(DEMO)
    assert str(ei.value) == cli_error_line(err)
    with pytest.raises(mhf.Error, match="peak"):
        mhf.rvt(KT, peak_factor="gumbel")
    with pytest.raises(mhf.Error, match="check"):
        mhf.rvt(KT, check=-1)


DESIGNS = [
    (["--target", "y6=8"], dict(target="y6=8")),
    (["--target", "y6=8"], dict(target=("y6", 8))),
    (["--target", "drift=0.004", "--storey-heights", "350,350,350,350,350,350",
      "--distribution", "stiffness"],
     dict(target=("drift", 0.004), storey_heights=[350] * 6, distribution="stiffness")),
    (["--target", "a6=600", "--sweep", "0.5:4:3"], dict(target="a6=600", sweep=(0.5, 4, 3))),
    (["--target", "y6=9", "--method", "nonlinear"], dict(target="y6=9", method="nonlinear")),
]


@pytest.mark.parametrize("k", range(len(DESIGNS)))
def test_design_equals_cli(tmp_path, k):
    args, kw = DESIGNS[k]
    rc, _, doc = cli("design", [DEMO] + args, tmp_path / "cli", "design.json")
    assert rc == 0 and doc is not None and doc["feasible"]
    assert mhf.design(DEMO, **kw) == doc
    assert mhf.design(mhf.read_case(DEMO), **kw) == doc


def test_design_output_and_case_object(tmp_path, monkeypatch):
    out = tmp_path / "kept"
    case = mhf.read_case(DEMO)
    d = mhf.design(case, "y6=8", output=out)
    assert (out / "design.yaml").is_file()
    # the designed case, read back: its gains are the document's
    designed = mhf.read_case(out / "design.yaml")
    assert {x.name: x.gain for x in designed.dampers} == d["gains"]
    # the Case remembers where it was read: another working folder changes nothing
    monkeypatch.chdir(tmp_path)
    assert mhf.design(case, "y6=8") == d


def test_design_infeasible_returns_document(tmp_path):
    rc, err, doc = cli("design", [DEMO, "--target", "y6=0.01"], tmp_path / "cli", "design.json")
    assert rc == 1 and doc is not None and doc["feasible"] is False
    with pytest.warns(RuntimeWarning, match="cannot be reached"):
        d = mhf.design(DEMO, "y6=0.01")
    assert d == doc
    assert d["achieved"]["linear"] > 0.01


def test_design_errors(tmp_path):
    rc, err, _ = cli("design", [DEMO, "--target", "q=1"], tmp_path / "cli", "design.json")
    assert rc == 2
    with pytest.raises(mhf.Error) as ei:
        mhf.design(DEMO, "q=1")
    assert str(ei.value) == cli_error_line(err) and ei.value.exit_code == 2
    with pytest.raises(mhf.Error, match="built from arrays"):
        mhf.design(mhf.Case(M=[1.0], K=[[4.0]]), "y1=1")
    with pytest.raises(mhf.Error, match="target"):
        mhf.design(DEMO, 8.0)
    with pytest.raises(mhf.Error, match="number"):
        mhf.design(DEMO, ("y6", "eight"))
    # a broken case file: its location
    bad = write(tmp_path / "bad.yaml", open(DEMO).read().replace("law: mhf", "law: mhx", 1))
    rc, err, _ = cli("design", [bad, "--target", "y6=8"], tmp_path / "cli2", "design.json")
    assert rc == 2
    with pytest.raises(mhf.Error) as ei:
        mhf.design(bad, "y6=8")
    e = ei.value
    assert str(e) == cli_error_line(err) and e.file == str(bad) and e.line > 1


def test_compare_equals_cli(tmp_path):
    run = tmp_path / "run"
    subprocess.run([MHF, "run", DEMO, "--method", "both", "-o", run], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rc, _, doc = cli("compare", [run, run / "nonlinear.csv", "--scale", "1.5"],
                     tmp_path / "cli", "comparison.json")
    assert rc == 0 and doc is not None
    d = mhf.compare(run, run / "nonlinear.csv", scale=1.5)
    assert d == doc
    assert not (run / "comparison.json").exists()  # RUN_DIR untouched
    # the ratio of a history to itself scaled by 1.5
    rc, _, doc = cli("compare", [run, run / "linear.csv", "--columns", "y6=y6"],
                     tmp_path / "cli2", "comparison.json")
    d = mhf.compare(run, run / "linear.csv", columns={"y6": "y6"})
    assert d == doc and list(d["columns"]) == ["y6"]
    assert abs(d["columns"]["y6"]["ratio"] - 1) < 1e-12


def test_compare_bad_file_location(tmp_path):
    run = tmp_path / "run"
    subprocess.run([MHF, "run", DEMO, "--method", "linear", "-o", run], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    other = write(tmp_path / "other.csv", "t,y1\n0,1\n0.01,2,3\n")
    rc, err, _ = cli("compare", [run, other], tmp_path / "cli", "comparison.json")
    assert rc == 2
    with pytest.raises(mhf.Error) as ei:
        mhf.compare(run, other)
    e = ei.value
    assert str(e) == cli_error_line(err)
    assert e.file == str(other) and e.line == 3 and e.column >= 1


def test_error_mapping():
    # exit status 1: a ComputeError (a RuntimeError and an mhf.Error)
    e = mhf._cli.error_from_stderr("mhf: warning: w\nmhf: a.yaml:4:7: did not converge\n", 1,
                                   "rvt")
    assert isinstance(e, mhf.ComputeError) and isinstance(e, RuntimeError)
    assert isinstance(e, mhf.Error) and e.exit_code == 1
    assert (e.file, e.line, e.column, e.message) == ("a.yaml", 4, 7, "did not converge")
    e = mhf._cli.error_from_stderr("mhf: rvt: --check needs a number\n", 2, "rvt")
    assert isinstance(e, ValueError) and not isinstance(e, mhf.ComputeError)
    assert e.file is None and e.message == "rvt: --check needs a number"


def test_docstrings():
    for f in (mhf.suite, mhf.spectrum, mhf.design, mhf.rvt, mhf.compare, mhf.executable):
        assert f.__doc__ and f.__name__ + "(" in f.__doc__
