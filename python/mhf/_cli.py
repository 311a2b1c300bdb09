"""Running the mhf executable that belongs to this package (suite, spectrum,
design, rvt, compare): the command line, the output folder, the JSON document
read back, and the CLI's one-line errors mapped to mhf.Error /
mhf.ComputeError. See docs/python.md ("Suites, spectra, design, random
vibration") for why these five run the tool instead of the library.
"""

import json as _json
import os as _os
import re as _re
import subprocess as _subprocess
import tempfile as _tempfile
import time as _time
import warnings as _warnings

from ._mhf import ComputeError, Error

# "mhf: FILE:LINE:COL: message" (cli_fail, mhf_error_format)
_LOCATED = _re.compile(r"^(?P<file>.+?):(?P<line>[0-9]+):(?P<col>[0-9]+): (?P<msg>.*)$")

# the library's mhf_status codes the CLI's exit status stands for (the status
# itself is not printed): 2 bad input (MHF_EINPUT), 1 a failure while
# computing (MHF_ENUMERIC)
_EINPUT, _ENUMERIC = -1, -6


def executable():
    """The path of the mhf executable this package runs: build/mhf next to a
    build tree's build/python, or PREFIX/bin/mhf of an installed package
    (found relative to the package, then at the configured prefix). Raises
    mhf.ComputeError when it is not there."""
    try:
        from . import _paths
    except ImportError:
        _paths = None
    here = _os.path.dirname(_os.path.abspath(__file__))
    tried = []
    for rel in getattr(_paths, "RELATIVE", ()) or ():
        tried.append(_os.path.normpath(_os.path.join(here, rel)))
    tried += list(getattr(_paths, "ABSOLUTE", ()) or ())
    for p in tried:
        if _os.path.isfile(p) and _os.access(p, _os.X_OK):
            return p
    raise _make(ComputeError, _ENUMERIC, "numerical failure",
                "the mhf executable of this package was not found (looked for %s); "
                "rebuild or reinstall mhf" % (", ".join(tried) or "nothing: no mhf/_paths.py"),
                None, None, None, 1)


def _make(cls, code, status, message, file, line, column, exit_code):
    text = message
    if file is not None and line is not None:
        text = "%s:%d:%d: %s" % (file, line, column, message)
    elif file is not None:
        text = "%s: %s" % (file, message)
    e = cls(text)
    e.code, e.status, e.message, e.exit_code = code, status, message, exit_code
    e.file, e.line, e.column = file, line, column
    return e


def error_from_stderr(stderr, rc, command):
    """The exception for the CLI's exit status rc (2: mhf.Error, otherwise
    mhf.ComputeError) from its last non-warning 'mhf: ...' line on stderr:
    'FILE:LINE:COL: message' fills file, line and column; 'FILE: message'
    fills file when FILE looks like a path (one word, not an option, not the
    command: an existing one, or with a '/' or '.')."""
    lines = [ln[5:] for ln in stderr.splitlines() if ln.startswith("mhf: ")
             and not ln.startswith("mhf: warning: ")]
    text = lines[-1] if lines else (stderr.strip().splitlines() or
                                    ["mhf %s failed (exit status %d)" % (command, rc)])[-1]
    file = line = column = None
    message = text
    m = _LOCATED.match(text)
    if m:
        file, line, column, message = m["file"], int(m["line"]), int(m["col"]), m["msg"]
    else:
        head, sep, tail = text.partition(": ")
        if (sep and head != command and not head.startswith("-") and head.split() == [head]
                and (_os.path.exists(head) or "/" in head or "." in head)):
            file, message = head, tail
    if rc == 2:
        return _make(Error, _EINPUT, "invalid input", message, file, line, column, 2)
    return _make(ComputeError, _ENUMERIC, "numerical failure", message, file, line, column, 1)


def _warn(stderr):
    for ln in stderr.splitlines():
        if ln.startswith("mhf: warning: "):
            _warnings.warn(ln[len("mhf: warning: "):], RuntimeWarning, stacklevel=4)


def run(command, args, document, output=None, partial_ok=False):
    """Run `mhf COMMAND ARGS... -o DIR` and return DIR/DOCUMENT as a dict.

    DIR is a temporary folder (removed afterwards) unless `output` names
    one (kept, with every file the command writes). Exit 0: the document.
    Exit 1 with partial_ok and the document written (a suite with failed
    runs, an infeasible design): the document as well. Otherwise the
    CLI's error as mhf.Error (exit 2) or mhf.ComputeError."""
    exe = executable()
    with _tempfile.TemporaryDirectory(prefix="mhf-%s-" % command) as tmp:
        out = _os.fspath(output) if output is not None else _os.path.join(tmp, "out")
        argv = [exe, command] + [_os.fspath(a) for a in args] + ["-o", out]
        start = _time.time_ns() - 2_000_000_000  # file systems with coarse times
        p = _subprocess.run(argv, stdin=_subprocess.DEVNULL, stdout=_subprocess.PIPE,
                            stderr=_subprocess.PIPE)
        stderr = p.stderr.decode("utf-8", "replace")
        path = _os.path.join(out, document)
        written = _os.path.isfile(path) and _os.stat(path).st_mtime_ns >= start
        if p.returncode == 0 or (p.returncode == 1 and partial_ok and written):
            _warn(stderr)
            if p.returncode != 0:  # what failed, as the CLI's last line says it
                lines = [ln for ln in stderr.splitlines()
                         if ln.startswith("mhf: ") and not ln.startswith("mhf: warning: ")]
                if lines:
                    _warnings.warn(lines[-1][5:], RuntimeWarning, stacklevel=3)
            with open(path, encoding="utf-8") as fp:
                return _json.load(fp)
        raise error_from_stderr(stderr, p.returncode, command)


def bad(message):
    """An mhf.Error for a bad argument found here (no file)."""
    return _make(Error, _EINPUT, "invalid input", message, None, None, None, 2)


def records_args(records):
    """--records DIR for each folder of records (a folder or a list of them)."""
    if records is None:
        return []
    if isinstance(records, (str, bytes, _os.PathLike)):
        records = [records]
    out = []
    for d in records:
        out += ["--records", _os.fsdecode(_os.fspath(d))]
    return out


def whole(name, v, lo, hi):
    """v as the text of a whole number in [lo, hi], else mhf.Error."""
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise bad("%s must be a whole number from %d to %d, not %r" % (name, lo, hi, v))
    return str(v)


def choice(name, v, allowed):
    if v not in allowed:
        raise bad("%s must be one of %s, not %r" % (name, ", ".join(allowed), v))
    return v


def number(name, v):
    """repr of a real number v (round-trip), else mhf.Error."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        try:
            v = float(v)
        except (TypeError, ValueError):
            raise bad("%s must be a number, not %r" % (name, v))
    return repr(float(v))
