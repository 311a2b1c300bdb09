#!/usr/bin/env bash
# `mhf rvt --check N`: the Monte Carlo means of stationary motions drawn
# from the PSD against the RVT estimate, on linear structures where both
# must agree:
#  - a viscous SDOF (no dampers: the stepper is linear too) under
#    Kanai-Tajimi, 100 runs: the rms of both methods within 4 standard
#    errors of RVT; the mean peaks within 4 standard errors plus 3 % (the
#    Der Kiureghian formula is an approximation of the mean peak; 400 runs
#    put it within 1 % here);
#  - frame6 Case III under Kanai-Tajimi, 30 runs, 2 threads: the linear
#    (FFT) rms of every output within 4 standard errors of RVT (the same
#    equivalent system), the check block keys of the contract, and the
#    same numbers with --jobs 1 (each run is a function of its seed alone);
#  - the command's usage errors and a case without excitation.psd.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
PY=/usr/bin/python3
$PY -c "import numpy" 2>/dev/null || { echo "SKIP: /usr/bin/python3 with NumPy is needed"; exit 77; }
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
fails=0
cat >"$SCRATCH/sdof_kt.yaml" <<'YAML'
name: sdof-kt
structure: {mass: [1.0], stiffness: [[39.47841760435743]], damping: {modal: 0.05}}
excitation:
  psd: {model: kanai-tajimi, S0: 2.0, omega_g: 15.6, zeta_g: 0.6, duration: 30}
YAML
"$MHF" rvt "$SCRATCH/sdof_kt.yaml" -o "$SCRATCH/sdof" --check 100 --jobs 2 >/dev/null
"$MHF" rvt "$SRC/cases/stochastic/frame6_kt.yaml" -o "$SCRATCH/f2" --check 30 --jobs 2 >/dev/null
"$MHF" rvt "$SRC/cases/stochastic/frame6_kt.yaml" -o "$SCRATCH/f1" --check 30 --jobs 1 >/dev/null
$PY - "$SCRATCH" <<'PY' || fails=$((fails+1))
import json, sys
d = sys.argv[1]; ok = True
def vals(v): return v if isinstance(v, list) else [v]
js = json.load(open(d + "/sdof/rvt.json")); c = js["check"]
worst_r = worst_p = 0
for meth in ("linear", "nonlinear"):
    m = c[meth]
    for key in ("displacement", "absolute_acceleration", "base_shear"):
        for rv, mm, se in zip(vals(js["responses"][key]["rms"]), vals(m["rms_mean"][key]), vals(m["rms_stderr"][key])):
            worst_r = max(worst_r, abs(mm - rv) / se)
        for pv, mm, se in zip(vals(js["responses"][key]["peak"]), vals(m["peak_mean"][key]), vals(m["peak_stderr"][key])):
            worst_p = max(worst_p, abs(mm - pv) / (4 * se + 0.03 * pv))
print(("PASS" if worst_r <= 4 else "FAIL") + ": SDOF: Monte Carlo rms within %.2f standard errors of RVT (tol 4)" % worst_r)
print(("PASS" if worst_p <= 1 else "FAIL") + ": SDOF: mean peaks within %.2f of (4 se + 3 %%) of RVT (tol 1)" % worst_p)
ok = worst_r <= 4 and worst_p <= 1 and c["runs"] == 100 and c["seeds"] == list(range(1, 101))
j2 = json.load(open(d + "/f2/rvt.json")); j1 = json.load(open(d + "/f1/rvt.json"))
c2 = j2["check"]
keys = set(c2) >= {"runs", "seeds", "linear", "nonlinear"} and all(
    set(c2[m]) == {"rms_mean", "rms_stderr", "peak_mean", "peak_stderr"} for m in ("linear", "nonlinear"))
w = 0
for key in ("displacement", "absolute_acceleration", "damper_deformation", "damper_force", "base_shear"):
    for rv, mm, se in zip(vals(j2["responses"][key]["rms"]), vals(c2["linear"]["rms_mean"][key]), vals(c2["linear"]["rms_stderr"][key])):
        w = max(w, abs(mm - rv) / se)
same = j1["check"] == c2
print(("PASS" if w <= 4 else "FAIL") + ": frame6: linear Monte Carlo rms of every output within %.2f standard errors of RVT (tol 4)" % w)
print(("PASS" if keys else "FAIL") + ": frame6: the check block has the contract's keys")
print(("PASS" if same else "FAIL") + ": frame6: --jobs 1 and --jobs 2 give the same check")
ok = ok and w <= 4 and keys and same
sys.exit(0 if ok else 1)
PY
# usage errors: exit 2, one line, nothing written
t() { # WANT ARGS...
  local want=$1; shift
  set +e; "$MHF" rvt "$@" >"$SCRATCH/out" 2>"$SCRATCH/err"; local rc=$?; set -e
  if [ $rc -eq 2 ] && [ "$(wc -l <"$SCRATCH/err")" -eq 1 ] && grep -Eq -- "$want" "$SCRATCH/err"; then
    echo "PASS: rvt $*: $(cat "$SCRATCH/err")"
  else
    echo "FAIL: rvt $*: exit $rc: $(cat "$SCRATCH/err")"; fails=$((fails+1))
  fi
}
t "needs a whole number from 2" "$SCRATCH/sdof_kt.yaml" -o "$SCRATCH/u" --check 1
t "needs der-kiureghian, vanmarcke or davenport" "$SCRATCH/sdof_kt.yaml" -o "$SCRATCH/u" --peak-factor gumbel
t "needs a whole number from 1 to 64" "$SCRATCH/sdof_kt.yaml" -o "$SCRATCH/u" --jobs 0
t "unknown option" "$SCRATCH/sdof_kt.yaml" -o "$SCRATCH/u" --frobnicate
t "which case" -o "$SCRATCH/u"
sed -e 's/^  psd: .*/  synthetic: {pga: 100, duration: 5}/' "$SCRATCH/sdof_kt.yaml" >"$SCRATCH/sdof_synth.yaml"
t "^mhf: [^:]+:[0-9]+:[0-9]+: mhf rvt needs an excitation.psd" "$SCRATCH/sdof_synth.yaml" -o "$SCRATCH/u"
cat >"$SCRATCH/undamped.yaml" <<'YAML'
structure: {mass: [1.0], stiffness: [[39.47841760435743]]}
excitation:
  psd: {model: white, S0: 1.0, cutoff: 100, duration: 20}
YAML
t "^mhf: [^:]+:2:1: mode 1 \\(1 Hz\\) has no damping" "$SCRATCH/undamped.yaml" -o "$SCRATCH/u"
[ ! -e "$SCRATCH/u" ] || { echo "FAIL: a refused run left $SCRATCH/u"; fails=$((fails+1)); }
# a PSD table reaching 1e150 Hz: the spectral moments overflow; it gave NaN
# peaks with exit status 0, now a numerical failure (exit 1), nothing written
printf 'f_hz,G\n0,1\n1e150,1\n' >"$SCRATCH/psd_wide.csv"
cat >"$SCRATCH/wide.yaml" <<'YAML'
structure: {mass: [1.0], stiffness: [[39.47841760435743]], damping: {modal: 0.05}}
excitation:
  psd: {model: table, table: psd_wide.csv, duration: 9}
YAML
set +e; "$MHF" rvt "$SCRATCH/wide.yaml" -o "$SCRATCH/w" >/dev/null 2>"$SCRATCH/err"; rc=$?; set -e
if [ $rc -eq 1 ] && [ "$(wc -l <"$SCRATCH/err")" -eq 1 ] && grep -q "^mhf: the RVT's result is not finite" "$SCRATCH/err" &&
  [ ! -e "$SCRATCH/w/rvt.json" ]; then
  echo "PASS: an overflowing PSD table: exit 1, $(cat "$SCRATCH/err")"
else
  echo "FAIL: an overflowing PSD table: exit $rc: $(cat "$SCRATCH/err")"; fails=$((fails+1))
fi
echo "$fails failed"
[ $fails -eq 0 ]
