#!/usr/bin/env bash
# The PSD estimated from a record (psd: {model: record}): its strong-motion
# window is the 5-95 % Arias interval (recomputed here from the samples),
# the duration defaults to that window, and the variance of the smoothed
# PSD equals the record's mean square over the window (the scaling of
# docs/stochastic.md), computed here independently; the RVT of the frame
# then converges like any table. Skips without the shared records.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}" "${RECORDS:=}"
PY=/usr/bin/python3
[ -d "$RECORDS" ] || { echo "SKIP: no records folder ($RECORDS)"; exit 77; }
$PY -c "import numpy" 2>/dev/null || { echo "SKIP: /usr/bin/python3 with NumPy is needed"; exit 77; }
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
rec=elcentro_1940_s00e_caltech_m_s2.txt
sed -n '/^units/,/^excitation:/p' "$SRC/cases/stochastic/frame6_kt.yaml" >"$SCRATCH/frame6_rec.yaml"
cat >>"$SCRATCH/frame6_rec.yaml" <<YAML
  psd:
    model: record
    record: {record: $rec, format: single, dt: 0.02, scale: 100.0}
YAML
"$MHF" rvt "$SCRATCH/frame6_rec.yaml" --records "$RECORDS" -o "$SCRATCH/o" >"$SCRATCH/stdout"
$PY - "$SCRATCH/o/rvt.json" "$RECORDS/$rec" <<'PY'
import json, sys
import numpy as np
js = json.load(open(sys.argv[1])); a = 100.0 * np.loadtxt(sys.argv[2]).ravel(); dt = 0.02
c = np.cumsum(a * a); k0 = int(np.argmax(c >= 0.05 * c[-1])); k1 = int(np.argmax(c >= 0.95 * c[-1]))
ms = float(np.mean(a[k0:k1 + 1] ** 2)); p = js["psd"]
checks = [
    ("window start = t5 of the Arias intensity", p["window"][0], k0 * dt, 1e-12),
    ("window end = t95", p["window"][1], k1 * dt, 1e-12),
    ("duration defaults to t95 - t5", js["duration"], (k1 - k0) * dt, 1e-12),
    ("window mean square", p["window_mean_square"], ms, 1e-12),
    ("PSD variance = window mean square", p["variance"], ms, 1e-9),
]
ok = js["quadrature"]["converged"]
for what, got, want, tol in checks:
    e = abs(got - want) / abs(want); good = e <= tol; ok = ok and good
    print(("PASS" if good else "FAIL") + ": %s: got %.12g want %.12g (rel %.2g, tol %g)" % (what, got, want, e, tol))
print(("PASS" if js["quadrature"]["converged"] else "FAIL") + ": the quadrature converged (%d evaluations)" % js["quadrature"]["evaluations"])
sys.exit(0 if ok else 1)
PY
