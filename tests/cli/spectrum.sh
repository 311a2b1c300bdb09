#!/usr/bin/env bash
# mhf spectrum (docs/design.md) on a record this test writes itself (no
# downloaded data): psv = omega sd and psa = omega^2 sd exactly; every
# point equal to `mhf run` on the equivalent SDOF case; MHF and coulomb
# points, linear and nonlinear, against the independent SDOF references of
# design_py/sdof_ref.py (1 %); the elastic oscillator's limits (short
# period, ten times below the record step, where the continuous response
# follows the piecewise-linear record: sa -> PGA, psa -> PGA; long period: sd -> the peak ground
# displacement of the piecewise-linear record from rest); bad SPEC files.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
PY=/usr/bin/python3
if ! $PY -c 'import numpy' 2>/dev/null; then echo "SKIP: $PY has no NumPy"; exit 77; fi
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH"
$PY - <<'PY'
import numpy as np
rng = np.random.default_rng(21)
dt, n = 0.01, 1000
t = np.arange(n) * dt
env = np.minimum(1.0, t / 1.5) * np.exp(-np.maximum(0.0, t - 6.0) * 0.8)
x = np.convolve(rng.standard_normal(n), np.exp(-np.arange(30) / 6.0), "same")
a = env * (x + 0.6 * np.sin(2 * np.pi * 1.1 * t))
a *= 300.0 / np.max(np.abs(a))
a[0] = 0.0
np.savetxt("motion.txt", a, fmt="%.17g")
PY
common='units: {force: kN, length: cm, time: s}
excitation:
  ground: {record: motion.txt, format: single, dt: 0.01}'
printf '%s\n' "name: test-mhf" "$common" "spectrum:" "  periods: [0.5, 1.0, 2.0]" \
  "  damping: 0.05" "  alpha: [0, 0.15, 0.4]" >mhf.yaml
printf '%s\n' "name: test-coulomb" "$common" "spectrum:" "  periods: [0.6, 1.5]" \
  "  damping: 0.05" "  law: coulomb" "  slip_ratio: [0.05, 0.2]" >coulomb.yaml
printf '%s\n' "name: test-limits" "$common" "spectrum:" "  periods: [0.001, 2000]" \
  "  damping: 0.02" "  alpha: [0]" "  duration: 10" >limits.yaml
printf '%s\n' "name: test-lag-brace" "$common" "spectrum:" \
  "  periods: {from: 0.4, to: 1.6, count: 2}" "  alpha: [0.2]" "  brace_ratio: 2.0" \
  "  tau: 0.05" >lagbrace.yaml
for s in mhf coulomb limits lagbrace; do
  "$MHF" spectrum $s.yaml -o out_$s --jobs 2 >/dev/null
done
# the equivalent SDOF case of every point, through mhf run
$PY - <<'PY'
import math
pts = [("mhf", T, p) for T in (0.5, 1.0, 2.0) for p in (0.0, 0.15, 0.4)]
pts += [("coulomb", T, p) for T in (0.6, 1.5) for p in (0.05, 0.2)]
pts += [("lagbrace", T, 0.2) for T in (0.4, 1.6)]
npts, dt = 1000, 0.01
pga = max(abs(float(x)) for x in open("motion.txt"))
for name, T, p in pts:
    w = 2 * math.pi / T
    k = w * w
    zeta = 0.05
    law = "coulomb" if name == "coulomb" else "mhf"
    gain = p * pga if law == "coulomb" else p * k
    extra = ", tau: 0.05, brace_stiffness: %r" % (2.0 * k) if name == "lagbrace" else ""
    text = """name: point
units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0]
  stiffness: [[%r]]
  damping: {matrix: [[%r]]}
dampers:
  - {name: d1, law: %s, mu: 1.0, gain: %r, L: [1.0]%s}
excitation:
  ground: {record: motion.txt, format: single, dt: 0.01}
analysis: {duration: %r}
""" % (k, 2.0 * zeta * w, law, gain, extra, npts * dt + 5.0 * T)
    open("point_%s_%r_%r.yaml" % (name, T, p), "w").write(text)
PY
for f in point_*.yaml; do
  "$MHF" run "$f" -o "run_${f%.yaml}" >/dev/null 2>&1
done
$PY - "$SRC/tests/cli/design_py" <<'PY'
import csv, glob, json, math, sys
sys.path.insert(0, sys.argv[1])
import sdof_ref
fails = 0
def check(ok, what):
    global fails
    if not ok:
        fails += 1
    print(("PASS: " if ok else "FAIL: ") + what)

rows = {}
for s in ("mhf", "coulomb", "limits", "lagbrace"):
    for r in csv.DictReader(open("out_%s/spectrum.csv" % s)):
        rows[(s, float(r["period"]), float(r["parameter"]), r["method"])] = r
    hdr = open("out_%s/spectrum.csv" % s).readline().strip()
    check(hdr == "period,parameter,method,sd,psv,psa,sa,force,ratio", s + ": the csv columns")
# psv, psa exactly; the ratio column
bad = 0
for (s, T, p, m), r in rows.items():
    w = 2 * math.pi / T
    sd = float(r["sd"])
    if float(r["psv"]) != w * sd or float(r["psa"]) != w * w * sd:
        bad += 1
    if m == "linear":
        nl = float(rows[(s, T, p, "nonlinear")]["sd"])
        if r["ratio"] == "" or float(r["ratio"]) != sd / nl:
            bad += 1
    elif r["ratio"] != "":
        bad += 1
check(bad == 0, "psv = omega sd and psa = omega^2 sd exactly, ratio = linear sd / nonlinear sd (%d rows)" % len(rows))

# each point is mhf run on its SDOF case (same plan, duration, stepper)
runs = sorted(glob.glob("run_point_*"))
check(len(runs) == 15, "15 equivalent SDOF cases ran")
for f in runs:
    name, T, p = f[len("run_point_"):].split("_")
    T, p = float(T), float(p)
    sm = json.load(open(f + "/summary.json"))
    for m in ("linear", "nonlinear"):
        pk = sm[m]["peaks"]
        r = rows[(name, T, p, m)]
        got = (float(r["sd"]), float(r["sa"]), float(r["force"]))
        want = (pk["displacement"][0], pk["absolute_acceleration"][0], pk["damper_force"][0])
        check(all(abs(a - b) <= 1e-12 * max(abs(b), 1e-300) for a, b in zip(got, want)),
              "%s T=%g p=%g %s equals mhf run: %r vs %r" % (name, T, p, m, got, want))

# against the independent references, 1 %
ag = [float(x) for x in open("motion.txt")]
pga = max(abs(x) for x in ag)
TOL = 0.01  # exact event-driven peaks vs the stepper's, the FFT's
for s, law in (("mhf", "mhf"), ("coulomb", "coulomb")):
    for (s2, T, p, m), r in sorted(rows.items()):
        if s2 != s:
            continue
        dur = len(ag) * 0.01 + 5 * T
        if m == "nonlinear":
            ref = sdof_ref.nonlinear(ag, 0.01, T, 0.05, law, p, pga, dur)
        else:
            # the same periodic FFT length as mhf's automatic padding
            nfft = json.load(open("run_point_%s_%r_%r/summary.json" % (s, T, p)))["linear"]["nfft"]
            ref = sdof_ref.linear(ag, 0.01, T, 0.05, law, p, pga, dur, nfft=nfft)
        for key in ("sd", "sa", "force"):
            a, b = float(r[key]), ref[key]
            if b == 0 and a == 0:
                continue
            lo = hi = b
            if key == "sa" and m == "nonlinear":
                # the absolute acceleration jumps where the friction force
                # does (at each reversal): the peak lies between the largest
                # sample and the supremum of the continuous signal
                lo = ref["sa_samples"]
            check(lo * (1 - TOL) <= a <= hi * (1 + TOL),
                  "%s T=%g p=%g %s %s: %.6g vs reference %.6g (%.2f %%)"
                  % (law, T, p, m, key, a, b, 100 * (a - b) / b))

# elastic limits
# (at T = dt the oscillator rings at every kink of the record: its true
# peak exceeds the PGA, which only the sample maxima hid)
w = 2 * math.pi / 0.001
for m in ("linear", "nonlinear"):
    r = rows[("limits", 0.001, 0.0, m)]
    check(abs(float(r["sa"]) - pga) <= 0.01 * pga, "T = 0.001 s %s: sa %.6g -> PGA %.6g" % (m, float(r["sa"]), pga))
    check(abs(float(r["psa"]) - pga) <= 0.02 * pga, "T = 0.001 s %s: psa %.6g -> PGA %.6g" % (m, float(r["psa"]), pga))
# peak ground displacement: a_g piecewise linear, from rest, over the 10 s
v = u = 0.0
pgd = 0.0
dt = 0.01
for k in range(len(ag) - 1):
    a0, a1 = ag[k], ag[k + 1]
    for q in range(1, 11):  # inside the interval too
        x = dt * q / 10
        uu = u + v * x + a0 * x * x / 2 + (a1 - a0) * x**3 / (6 * dt)
        pgd = max(pgd, abs(uu))
    u += v * dt + dt * dt * (2 * a0 + a1) / 6
    v += dt * (a0 + a1) / 2
for m in ("nonlinear", "linear"):
    r = rows[("limits", 2000.0, 0.0, m)]
    check(abs(float(r["sd"]) - pgd) <= 0.01 * pgd, "T = 2000 s %s: sd %.6g -> peak ground displacement %.6g" % (m, float(r["sd"]), pgd))
# small damping: true and pseudo acceleration close
for T in (0.5, 1.0, 2.0):
    r = rows[("mhf", T, 0.0, "nonlinear")]
    check(abs(float(r["sa"]) - float(r["psa"])) <= 0.1 * float(r["psa"]),
          "T = %g alpha 0: sa %.6g ~ psa %.6g (5 %% damping)" % (T, float(r["sa"]), float(r["psa"])))
js = json.load(open("out_mhf/spectrum.json"))
check(js["spectrum"]["grid"] == [0.5, 1.0, 2.0] and len(js["ratio"]) == 3, "spectrum.json echoes the grid and the ratios")
print("%d failed" % fails)
sys.exit(1 if fails else 0)
PY
# the pictures: PNG and SVG of each spectrum
"$MHF" spectrum lagbrace.yaml -o out_plot --plot >/dev/null
for b in spectrum_sd spectrum_psa spectrum_sa spectrum_ratio; do
  for e in png svg; do
    if [ ! -s out_plot/$b.$e ]; then echo "FAIL: --plot did not draw $b.$e"; exit 1; fi
  done
done
echo "PASS: --plot draws spectrum_sd, _psa, _sa, _ratio (PNG and SVG)"
# bad SPEC files: one line, FILE:LINE:COL, exit 2, nothing written
bad() {
  printf '%s\n' "$2" >bad.yaml
  set +e
  "$MHF" spectrum bad.yaml -o out_bad >out.txt 2>err.txt
  rc=$?
  set -e
  if [ $rc -ne 2 ] || [ "$(wc -l <err.txt)" -ne 1 ] || ! grep -q "^mhf: bad.yaml:$1:" err.txt; then
    echo "FAIL: bad SPEC ($3): exit $rc, stderr:"; cat err.txt; exit 1
  fi
  if [ -e out_bad/spectrum.csv ]; then echo "FAIL: output written for a bad SPEC"; exit 1; fi
  echo "PASS: bad SPEC ($3): $(cat err.txt)"
}
bad 4 "$common
spectrum: {periods: [1], alpha: [0.1], alhpa: 2}" "unknown key"
bad 4 "$common
  suite: ../suites/frame6_records.yaml
spectrum: {periods: [1], alpha: [0.1]}" "ground and suite together"
bad 4 "$common
spectrum: {periods: [1, 0.5], alpha: [0.1]}" "periods not increasing"
bad 4 "$common
spectrum: {periods: [1], law: coulomb, alpha: [0.1]}" "alpha with coulomb"
bad 4 "$common
spectrum: {periods: {from: 0.1, to: 1, count: 0}, alpha: [0.1]}" "count 0"
bad 4 "$common
spectrum: {periods: [1], alpha: [-0.1]}" "negative alpha"
bad 4 "$common
spectrum: {periods: [1], alpha: [0.1], method: bothh}" "unknown method"
bad 3 "units: {force: kN}
excitation:
  ground: {record: missing_record.txt, format: single, dt: 0.01}
spectrum: {periods: [1], alpha: [0.1]}" "missing record"
bad 2 "units: {force: kN}
excitation:
  ground: {record: motion.txt, format: single, dt: 0.01, direction: [2]}
spectrum: {periods: [1], alpha: [0.1]}" "a direction"
echo "all passed"
