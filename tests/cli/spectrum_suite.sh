#!/usr/bin/env bash
# mhf spectrum over a record suite (docs/design.md, issue 21) on motions
# this test makes itself (no downloaded data): a suite of three records
# (two synthetic, one record file found by --records) at two intensities.
#  - spectrum.csv: the columns record,intensity then the one-record columns;
#    every row equal (bit for bit) to the one-record spectrum of that
#    record at that intensity (`ground` / `synthetic` of the same motion);
#  - spectrum_stats.csv: median and log_std recomputed in NumPy from the
#    rows (sample median, sample standard deviation of ln with count - 1);
#  - the results do not depend on --jobs (byte-identical files);
#  - coulomb: the slip force follows each record's own PGA;
#  - bad inputs: a missing suite file (the SPEC's FILE:LINE:COL, exit 2),
#    a suite file with an error (its FILE:LINE:COL, exit 2), a record that
#    cannot be found (the suite's FILE:LINE:COL, its rows left out, the
#    others written, exit 1: as `mhf suite` makes its runs error rows).
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
PY=/usr/bin/python3
if ! $PY -c 'import numpy' 2>/dev/null; then echo "SKIP: $PY has no NumPy"; exit 77; fi
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH/suites" "$SCRATCH/recs"
cd "$SCRATCH"
$PY - <<'PY'
import numpy as np
rng = np.random.default_rng(5)
dt, n = 0.01, 700
t = np.arange(n) * dt
a = np.convolve(rng.standard_normal(n), np.exp(-np.arange(25) / 5.0), "same")
a *= np.minimum(1.0, t / 1.0) * np.exp(-np.maximum(0.0, t - 4.0) * 0.7)
a *= 180.0 / np.max(np.abs(a))
a[0] = 0.0
np.savetxt("recs/motion.txt", a, fmt="%.17g")
PY
cat >suites/three.yaml <<'EOF'
name: three
case: no_case_needed.yaml
records:
  - {name: kt1, synthetic: {model: kanai-tajimi, pga: 250, duration: 7, dt: 0.01, seed: 11}}
  - {name: file, record: motion.txt, format: single, dt: 0.01, scale: 1.5}
  - {name: wn2, synthetic: {model: clough-penzien, pga: 300, duration: 6, dt: 0.01, seed: 12}}
intensities: [0.5, 1]
EOF
units='units: {force: kN, length: cm, time: s}'
grid='  periods: [0.3, 0.8, 2.0]
  damping: 0.05'
printf '%s\n' "name: s-mhf" "$units" "excitation:" "  suite: suites/three.yaml" "spectrum:" \
  "$grid" "  alpha: [0, 0.1, 0.3]" >mhf.yaml
printf '%s\n' "name: s-coulomb" "$units" "excitation:" "  suite: suites/three.yaml" "spectrum:" \
  "$grid" "  law: coulomb" "  slip_ratio: [0.05, 0.2]" >coulomb.yaml
for s in mhf coulomb; do
  "$MHF" spectrum $s.yaml -o out_$s --records recs --jobs 2 >/dev/null
done
"$MHF" spectrum mhf.yaml -o out_mhf_j1 --records recs --jobs 1 >/dev/null
for f in spectrum.csv spectrum_stats.csv spectrum.json; do
  if ! cmp -s out_mhf/$f out_mhf_j1/$f; then echo "FAIL: $f differs between --jobs 1 and 2"; exit 1; fi
done
echo "PASS: --jobs 1 and --jobs 2 write the same bytes"

# the one-record spectra of the same motions
one() { # name excitation-line law-lines intensity-tag source
  printf '%s\n' "name: one" "$units" "excitation:" "  $2" "spectrum:" "$grid" "$3" >one_$1_$4.yaml
  "$MHF" spectrum one_$1_$4.yaml -o one_$1_$4 --records recs >/dev/null
}
for law in mhf coulomb; do
  if [ $law = mhf ]; then ll="  alpha: [0, 0.1, 0.3]"; else ll="  law: coulomb
  slip_ratio: [0.05, 0.2]"; fi
  for x in 0.5 1; do
    p1=$($PY -c "print(250 * $x)"); p3=$($PY -c "print(300 * $x)"); sc=$($PY -c "print(1.5 * $x)")
    one ${law}_kt1 "synthetic: {model: kanai-tajimi, pga: $p1, duration: 7, dt: 0.01, seed: 11}" "$ll" $x
    one ${law}_file "ground: {record: motion.txt, format: single, dt: 0.01, scale: $sc}" "$ll" $x
    one ${law}_wn2 "synthetic: {model: clough-penzien, pga: $p3, duration: 6, dt: 0.01, seed: 12}" "$ll" $x
  done
done

$PY - <<'PY'
import csv, json, math, sys
import numpy as np
fails = 0
def check(ok, what):
    global fails
    fails += 0 if ok else 1
    print(("PASS: " if ok else "FAIL: ") + what)

for law in ("mhf", "coulomb"):
    d = "out_" + law
    hdr = open(d + "/spectrum.csv").readline().strip()
    check(hdr == "record,intensity,period,parameter,method,sd,psv,psa,sa,force,ratio",
          law + ": spectrum.csv columns")
    shdr = open(d + "/spectrum_stats.csv").readline().strip()
    check(shdr == "period,parameter,method,intensity,key,median,log_std",
          law + ": spectrum_stats.csv columns")
    rows = list(csv.DictReader(open(d + "/spectrum.csv")))
    nparam = 3 if law == "mhf" else 2
    check(len(rows) == 3 * 2 * 3 * nparam * 2, law + ": one row per record, intensity, period, parameter, method (%d)" % len(rows))
    # every row is the one-record spectrum's row, bit for bit
    bad = 0
    for r in rows:
        one = "one_%s_%s_%s/spectrum.csv" % (law, r["record"], r["intensity"])
        ref = {(q["period"], q["parameter"], q["method"]): q for q in csv.DictReader(open(one))}
        q = ref[(r["period"], r["parameter"], r["method"])]
        for k in ("sd", "psv", "psa", "sa", "force", "ratio"):
            if q[k] != r[k]:
                bad += 1
                print("  differs: %s %s %s: %s vs %s" % (one, k, r, r[k], q[k]))
    check(bad == 0, law + ": every row equals the one-record spectrum of its record and intensity")
    # the statistics, recomputed
    stats = list(csv.DictReader(open(d + "/spectrum_stats.csv")))
    keys = ("sd", "psv", "psa", "sa", "force", "ratio")
    want = 3 * nparam * 2 * (5 + 6)  # periods x params x intensities x (nonlinear 5 + linear 6 keys)
    check(len(stats) == want, law + ": %d statistics rows (want %d)" % (len(stats), want))
    bad = 0
    for s in stats:
        vals = [float(r[s["key"]]) for r in rows
                if r["period"] == s["period"] and r["parameter"] == s["parameter"]
                and r["method"] == s["method"] and r["intensity"] == s["intensity"]
                and r[s["key"]] != ""]
        if len(vals) != 3:
            bad += 1
            continue
        med = float(np.median(vals))
        ok = float(s["median"]) == med or abs(float(s["median"]) - med) <= 1e-15 * abs(med)
        if all(v > 0 for v in vals):
            ls = float(np.std(np.log(vals), ddof=1))
            ok = ok and s["log_std"] != "" and abs(float(s["log_std"]) - ls) <= 1e-12 * max(ls, 1e-300) + 1e-15
        else:
            ok = ok and s["log_std"] == ""
        if not ok:
            bad += 1
            print("  statistics differ: %r (median %r, log_std %r)" % (s, med, vals))
    check(bad == 0, law + ": median and log_std recomputed from the rows (%d rows)" % len(stats))
    js = json.load(open(d + "/spectrum.json"))
    ex = js["excitation"]
    check(ex["kind"] == "suite" and ex["name"] == "three" and ex["intensities"] == [0.5, 1]
          and [r["name"] for r in ex["records"]] == ["kt1", "file", "wn2"] and js["failed"] == [],
          law + ": spectrum.json echoes the suite")
# homogeneity of the linear MHF estimate: intensity 0.5 is half of 1
rows = list(csv.DictReader(open("out_mhf/spectrum.csv")))
idx = {(r["record"], r["intensity"], r["period"], r["parameter"], r["method"]): r for r in rows}
bad = 0
for (rec, x, T, p, m), r in idx.items():
    if x == "0.5" and m == "linear":
        full = float(idx[(rec, "1", T, p, m)]["sd"])
        bad += abs(2 * float(r["sd"]) - full) > 1e-9 * full
check(bad == 0, "the linear MHF estimate is homogeneous: sd at intensity 0.5 is half that at 1")
js = json.load(open("out_coulomb/spectrum.json"))
pgas = {(r["name"], u["intensity"]): u["pga"] for r in js["excitation"]["records"] for u in r["runs"]}
check(pgas[("kt1", 1)] == 250 and pgas[("wn2", 0.5)] == 150,
      "coulomb: each record's PGA at each intensity is echoed (slip force per run)")
print("%d failed" % fails)
sys.exit(1 if fails else 0)
PY

# the pictures: the median spectra
"$MHF" spectrum mhf.yaml -o out_plot --records recs --plot >/dev/null 2>&1
for b in spectrum_sd spectrum_psa spectrum_sa spectrum_ratio; do
  for e in png svg; do
    if [ ! -s out_plot/$b.$e ]; then echo "FAIL: --plot over a suite did not draw $b.$e"; exit 1; fi
  done
done
echo "PASS: --plot over a suite draws spectrum_sd, _psa, _sa, _ratio (PNG and SVG)"

# bad inputs
expect() { # exit-code pattern what
  if [ "$rc" -ne "$1" ] || ! grep -q "$2" err.txt; then
    echo "FAIL: $3: exit $rc, stderr:"; cat err.txt; exit 1
  fi
  echo "PASS: $3: $(grep "$2" err.txt | head -1)"
}
printf '%s\n' "name: b" "$units" "excitation:" "  suite: suites/missing.yaml" "spectrum:" \
  "  periods: [1]" "  alpha: [0.1]" >bad1.yaml
set +e; "$MHF" spectrum bad1.yaml -o out_bad1 >/dev/null 2>err.txt; rc=$?; set -e
expect 2 "^mhf: bad1.yaml:4:[0-9]*: excitation.suite suites/missing.yaml" "a missing suite file"
[ "$(wc -l <err.txt)" -eq 1 ] && [ ! -e out_bad1 ] || { echo "FAIL: a missing suite: more than one line or output"; exit 1; }
printf '%s\n' "case: x.yaml" "records:" "  - {record: motion.txt, format: single, dt: 0.01, scael: 2}" >suites/typo.yaml
sed 's#suites/missing.yaml#suites/typo.yaml#' bad1.yaml >bad2.yaml
set +e; "$MHF" spectrum bad2.yaml -o out_bad2 >/dev/null 2>err.txt; rc=$?; set -e
expect 2 "^mhf: suites/typo.yaml:3:[0-9]*:.*scael" "a suite file with an unknown key"
[ ! -e out_bad2 ] || { echo "FAIL: output written for a bad suite file"; exit 1; }
cat >suites/gone.yaml <<'EOF'
case: x.yaml
records:
  - {name: ok, synthetic: {pga: 200, duration: 5, dt: 0.01, seed: 3}}
  - {name: gone, record: not_there.txt, format: single, dt: 0.01}
  - {name: ok2, synthetic: {pga: 100, duration: 5, dt: 0.01, seed: 4}}
EOF
sed 's#suites/missing.yaml#suites/gone.yaml#' bad1.yaml >bad3.yaml
set +e; "$MHF" spectrum bad3.yaml -o out_bad3 >/dev/null 2>err.txt; rc=$?; set -e
expect 1 "^mhf: suites/gone.yaml:4:[0-9]*:.*not_there.txt" "a record that cannot be found"
grep -q "1 of 3 points failed\|2 of 6 points failed\|points failed" err.txt || { echo "FAIL: no failure count"; exit 1; }
$PY - <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open("out_bad3/spectrum.csv")))
js = json.load(open("out_bad3/spectrum.json"))
st = list(csv.DictReader(open("out_bad3/spectrum_stats.csv")))
ok = sorted({r["record"] for r in rows}) == ["ok", "ok2"] and len(js["failed"]) == 1 \
    and js["failed"][0]["record"] == "gone" and "not_there.txt" in js["failed"][0]["error"]
ok = ok and all(s["median"] != "" for s in st)
print(("PASS" if ok else "FAIL") + ": the other records' rows and statistics are written, the failed record listed")
sys.exit(0 if ok else 1)
PY
echo "all passed"
