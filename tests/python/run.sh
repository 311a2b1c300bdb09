#!/usr/bin/env bash
# ctest's python.pytest: the module's tests (tests/python/test_*.py) with
# pytest, by the interpreter the module was built for. Skips (77), saying
# why, when the module was not built or that interpreter has no pytest.
set -u
: "${SRC:?}"
if [ -z "${MHF_PYTHON_EXE:-}" ]; then
  echo "SKIP: the mhf Python module was not built (MHF_PYTHON=OFF, the sanitizers, or no Python 3 with development files and NumPy)"
  exit 77
fi
if ! "$MHF_PYTHON_EXE" -c "import pytest" 2>/dev/null; then
  echo "SKIP: $MHF_PYTHON_EXE has no pytest (apt-get install python3-pytest)"
  exit 77
fi
export PYTHONDONTWRITEBYTECODE=1
cd "${SCRATCH:-/tmp}" 2>/dev/null || cd /tmp
exec "$MHF_PYTHON_EXE" -m pytest -q -rs -p no:cacheprovider "$SRC/tests/python"
