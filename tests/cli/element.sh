#!/usr/bin/env bash
# `mhf element`: element.csv columns; loop area per cycle under a sine
# (MHF 4 mu g d0^2, Reid half of it; MODEL.md 2.1); homogeneity of degree
# one (delta x b gives f x b, E5); the CSV input against the formula;
# --describe against the closed forms (ideal MHF j 4 mu g / pi, Reid
# j 2 mu e / pi, viscous j W c, Coulomb j 4 mu N / (pi d0)); bad input exits
# 2 with one line "mhf: message".
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
fails=0
ok() { echo "PASS: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails+1)); }

# --- columns and loop areas: d0 = 0.3, 1 Hz, 4 cycles, 20000 steps a cycle
for law in mhf reid; do
  "$MHF" element $law --mu 0.2 --gain 50 --delta '0.3*sin(2*pi*t)' --duration 4 --dt 5e-5 \
    -o "$SCRATCH/$law" >/dev/null 2>"$SCRATCH/err" || bad "$law: element run failed: $(cat "$SCRATCH/err")"
done
python3 - "$SCRATCH" <<'PY' || fails=$((fails+1))
import csv, math, sys
d = sys.argv[1]; fails = 0
def load(law):
    rows = list(csv.reader(open(d + "/" + law + "/element.csv")))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]
for law, want in (("mhf", 4 * 0.2 * 50 * 0.3**2), ("reid", 2 * 0.2 * 50 * 0.3**2)):
    head, rows = load(law)
    if head != ["t", "delta", "P", "N", "f"]:
        print("FAIL: %s: header %s" % (law, head)); fails += 1; continue
    if len(rows) != 80001:
        print("FAIL: %s: %d rows, want 80001" % (law, len(rows))); fails += 1
    # one cycle after the first: t in [1, 2], loop area = sum of f d(delta)
    # (trapezoid; the jumps of f sit at the peaks where d(delta) ~ h^2, so
    # the error is O(h^2): 1e-6 with h = 5e-5 s on a 1 s cycle)
    area = 0.0
    for a, b in zip(rows, rows[1:]):
        if a[0] >= 1.0 - 1e-12 and b[0] <= 2.0 + 1e-12:
            area += 0.5 * (a[4] + b[4]) * (b[1] - a[1])
    err = abs(area - want) / want
    good = err <= 1e-6
    print("%s: %s loop area per cycle %.9g want %.9g (rel err %.2g, tol 1e-6)"
          % ("PASS" if good else "FAIL", law, area, want, err))
    fails += not good
    # the contact force: MHF N = g |P| after the first peak
    if law == "mhf":
        worst = max(abs(r[3] - 50 * abs(r[2])) for r in rows if r[0] > 0.3)
        good = worst <= 1e-12
        print("%s: mhf N = g |P| (worst %.2g)" % ("PASS" if good else "FAIL", worst))
        fails += not good
sys.exit(1 if fails else 0)
PY

# --- homogeneity: delta x b gives f x b (b = 3 and -2.5), with a lag and a brace
expr='sin(2*pi*t)*exp(-0.2*t)'
for b in 1 3 -2.5; do
  "$MHF" element mhf --mu 0.1 --gain 1 --tau 0.05 --brace 1 --delta "$b*($expr)" \
    -o "$SCRATCH/h_$b" >/dev/null 2>"$SCRATCH/err" || bad "homogeneity b = $b: run failed: $(cat "$SCRATCH/err")"
done
python3 - "$SCRATCH" <<'PY' || fails=$((fails+1))
import csv, sys
d = sys.argv[1]; fails = 0
def load(b):
    return [[float(x) for x in r] for r in list(csv.reader(open(d + "/h_%s/element.csv" % b)))[1:]]
base = load("1"); fmax = max(abs(r[4]) for r in base)
for b in ("3", "-2.5"):
    rows = load(b); bb = float(b)
    worst = max(abs(r[4] - bb * q[4]) for r, q in zip(rows, base)) / (abs(bb) * fmax)
    # 1e-12: the same arithmetic on scaled numbers, rounding only
    good = worst <= 1e-12 and len(rows) == len(base)
    print("%s: homogeneity: delta x %s gives f x %s (worst %.2g of the peak, tol 1e-12)"
          % ("PASS" if good else "FAIL", b, b, worst))
    fails += not good
sys.exit(1 if fails else 0)
PY

# --- CSV input: the same deformation as a table, rates by the 3-point formula
python3 - "$SCRATCH/in.csv" <<'PY'
import math, sys
with open(sys.argv[1], "w") as f:
    f.write("t,delta\n")
    for k in range(4001):
        t = k * 5.0 / 4000
        f.write("%.17g,%.17g\n" % (t, math.sin(2 * math.pi * t) * math.exp(-0.2 * t)))
PY
"$MHF" element mhf --mu 0.1 --gain 1 --tau 0.05 --brace 1 --csv "$SCRATCH/in.csv" -o "$SCRATCH/csv" \
  >/dev/null 2>"$SCRATCH/err" || bad "csv: run failed: $(cat "$SCRATCH/err")"
python3 - "$SCRATCH" <<'PY' || fails=$((fails+1))
import csv, sys
d = sys.argv[1]
a = [[float(x) for x in r] for r in list(csv.reader(open(d + "/csv/element.csv")))[1:]]
b = [[float(x) for x in r] for r in list(csv.reader(open(d + "/h_1/element.csv")))[1:]]
fmax = max(abs(r[4]) for r in b)
worst = max(abs(p[4] - q[4]) for p, q in zip(a, b)) / fmax
# 1e-5: the 3-point rates differ from the exact ones by (w h)^2 / 6 = 1.6e-5
# relative; the force follows the located peaks, which move by less
good = len(a) == len(b) and worst <= 1e-5
print("%s: csv input = formula input (worst %.2g of the peak force, tol 1e-5)"
      % ("PASS" if good else "FAIL", worst))
sys.exit(0 if good else 1)
PY

# --- describing functions against closed forms
"$MHF" element mhf --mu 0.2 --gain 50 --describe --freq 0.5,3 --amplitude 0.01,2 >"$SCRATCH/d_mhf.csv" &&
"$MHF" element reid --mu 0.2 --gain 50 --describe --freq 0.5,3 --amplitude 0.01,2 >"$SCRATCH/d_reid.csv" &&
"$MHF" element viscous --gain 7 --describe --freq 0.5,3 --amplitude 0.01,2 >"$SCRATCH/d_visc.csv" &&
"$MHF" element coulomb --mu 0.2 --gain 3 --describe --freq 0.5,3 --amplitude 0.01,2 >"$SCRATCH/d_coul.csv" &&
"$MHF" element mhf --mu 0.2 --gain 50 --tau 0.05 --describe --freq 0.5,3 --amplitude 0.01,2 >"$SCRATCH/d_lag.csv" ||
  bad "--describe runs"
python3 - "$SCRATCH" <<'PY' || fails=$((fails+1))
import csv, math, sys
d = sys.argv[1]; fails = 0
want = {"mhf": lambda f, a: 4 * 0.2 * 50 / math.pi,
        "lag": lambda f, a: 4 * 0.2 * 50 / math.pi,
        "reid": lambda f, a: 2 * 0.2 * 50 / math.pi,
        "visc": lambda f, a: 2 * math.pi * f * 7,
        "coul": lambda f, a: 4 * 0.2 * 3 / (math.pi * a)}
for name, fn in want.items():
    rows = list(csv.reader(open(d + "/d_%s.csv" % name)))
    if rows[0] != ["freq_hz", "amplitude", "k_real", "k_imag"] or len(rows) != 5:
        print("FAIL: %s: header/rows %s" % (name, rows[:2])); fails += 1; continue
    for r in rows[1:]:
        f, a, kr, ki = map(float, r)
        w = fn(f, a)
        # 1e-7: the numerical describing function (32766 steps per cycle)
        e = max(abs(kr), abs(ki - w)) / w
        good = e <= 1e-7
        if not good:
            print("FAIL: describe %s f %g d0 %g: %g + j %g, want j %g" % (name, f, a, kr, ki, w))
        fails += not good
    print("%s: describe %s = closed form at 2 frequencies x 2 amplitudes" % ("PASS" if fails == 0 else "FAIL", name))
sys.exit(1 if fails else 0)
PY

# --- --plot draws the pictures (when the binary has PLplot)
if "$MHF" element mhf --delta 'sin(2*pi*t)*exp(-0.2*t)' -o "$SCRATCH/plot" --plot >/dev/null 2>"$SCRATCH/err"; then
  if ls "$SCRATCH/plot" | grep -q '^element_loop\.'; then ok "--plot draws element_loop"; else bad "--plot drew nothing: $(ls "$SCRATCH/plot")"; fi
else
  grep -qi "plplot\|not built" "$SCRATCH/err" && ok "--plot: no PLplot in this build ($(cat "$SCRATCH/err"))" || bad "--plot failed: $(cat "$SCRATCH/err")"
fi

# --- bad input: exit 2, one line "mhf: ..."
check_bad() { # regex args...
  local want=$1; shift
  "$MHF" element "$@" -o "$SCRATCH/bad" >/dev/null 2>"$SCRATCH/err"; local rc=$?
  local lines; lines=$(wc -l <"$SCRATCH/err")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -Eq "^mhf: .*$want" "$SCRATCH/err"; then ok "bad input ($*): $(cat "$SCRATCH/err")"
  else bad "bad input ($*): exit $rc, $lines lines: $(cat "$SCRATCH/err")"; fi
}
check_bad "column 11: expected '\)'" mhf --delta 'sin(2*pi*t'
check_bad "column 3: unknown name 'sine'" mhf --delta '1+sine(t)'
check_bad "column 2: unexpected 't'" mhf --delta '2t'
check_bad "column 5: the expression ends too early" mhf --delta 't*3+'
check_bad "max takes two arguments" mhf --delta 'max(t)'
check_bad "not finite .* at t = 0" mhf --delta 'log(t)'
check_bad "unknown law 'mhff' \(did you mean 'mhf'\?\)" mhff --delta t
check_bad "--mu needs a number" mhf --mu x --delta t
check_bad "--delta EXPR or --csv FILE" mhf
check_bad "must be >= 0" mhf --gain -1 --delta t
check_bad "--freq: every value must be > 0" mhf --describe --freq 1,-2
check_bad "unknown option '--frobnicate'" mhf --frobnicate --delta t
printf 't,delta\n0,0\n1,1\n1,2\n' >"$SCRATCH/bad.csv"
check_bad "bad.csv:4: t must increase" mhf --csv "$SCRATCH/bad.csv"
check_bad "viscous damper with a connector" viscous --brace 3 --delta t

echo "$fails failed"
[ $fails -eq 0 ]
