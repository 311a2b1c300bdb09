#!/usr/bin/env bash
# The linear method's memory follows what it writes (docs/linear.md,
# "Memory follows what is written"): a 200-storey shear chain with an MHF
# damper in every storey, a 20-s synthetic motion, every output (800
# channels of 1001 samples; the lightly damped chain pads the FFT to about
# 38 times the record). Holding every channel's spectrum, as the linear
# method did before, takes 800 x (nfft / 2 + 1) x 16 bytes (about 250 MB);
# the windowed transform holds one pair of groups of bins (at most 64 MB
# plus the window) besides the history. Checked with the peak RSS of the
# process (getrusage of the child): the run with every output may exceed
# the run with one output by at most the 64 MB of the groups plus six
# times the CSV written (the history, its window accumulator, the CSV text
# and slack), and stays below half of the spectra of every channel; the
# two runs agree on the top displacement.
set -u
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}"
# (under AddressSanitizer the RSS is the shadow memory's and the freed
# blocks' in quarantine: nothing to measure)
if grep -q -a __asan_init "$MHF"; then
  echo "SKIP: $MHF is built with AddressSanitizer: its peak RSS says nothing"
  exit 77
fi
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
cd "$SCRATCH" || exit 1
fail=0
ok() { echo "PASS: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" - <<'PY'
n = 200
rows = lambda v: "[" + ", ".join([v] * n) + "]"
dampers = "".join("  - {name: s%d, law: mhf, mu: 0.2, gain: 500, brace_stiffness: 2000, L: %s}\n"
                  % (k, "{1: 1}" if k == 1 else "{%d: -1, %d: 1}" % (k - 1, k)) for k in range(1, n + 1))
head = ("name: mem200\nunits: {force: kN, length: cm, time: s}\nstructure:\n  chain:\n"
        "    masses: %s\n    stiffnesses: %s\n  damping: {rayleigh: {mass: 0.0099}}\ndampers:\n%s"
        "excitation:\n  synthetic: {pga: 300, duration: 20, dt: 0.02, seed: 7}\nanalysis:\n  duration: 20\n"
        % (rows("1"), rows("1000"), dampers))
open("all.yaml", "w").write(head)
open("one.yaml", "w").write(head + "  outputs: {dofs: [%d], dampers: []}\n" % n)
PY
measure() { # CASE OUT -> "seconds peak_rss_kb" of `mhf run CASE --method linear -o OUT`
  "$py" -c 'import resource, subprocess, sys, time
t = time.monotonic()
r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
t = time.monotonic() - t
if r.returncode:
    sys.stderr.write(r.stderr.decode()); sys.exit(1)
print("%.3f %d" % (t, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss))' \
    "$MHF" run "$1" --method linear -o "$2"
}
m_all=$(measure all.yaml out_all) || { bad "mhf run all.yaml"; exit 1; }
m_one=$(measure one.yaml out_one) || { bad "mhf run one.yaml"; exit 1; }
"$py" - "$m_all" "$m_one" <<'PY' && ok "peak RSS follows what is written" || bad "peak RSS"
import json, os, sys
t_all, rss_all = map(float, sys.argv[1].split()); t_one, rss_one = map(float, sys.argv[2].split())
j = json.load(open("out_all/summary.json"))["linear"]
nfft, csv = j["nfft"], os.path.getsize("out_all/linear.csv")
spectra = 800 * (nfft // 2 + 1) * 16
extra = (rss_all - rss_one) * 1024
allowed = 64 * 2**20 + 6 * csv
print("nfft %d, CSV %.1f MB, every channel's spectra %.0f MB; peak RSS %.1f MB (every output, %.2f s), "
      "%.1f MB (one output, %.2f s): %.1f MB more, allowed %.1f MB" % (
          nfft, csv / 1e6, spectra / 1e6, rss_all / 1024, t_all, rss_one / 1024, t_one, extra / 1e6,
          allowed / 1e6))
assert nfft > 30 * 1001, nfft  # the padding this test is about
assert extra <= allowed, (extra, allowed)
assert rss_all * 1024 < spectra / 2, (rss_all, spectra)
PY
"$py" - <<'PY' && ok "one output and every output agree on the top displacement" || bad "top peaks differ"
import json
a = json.load(open("out_all/summary.json"))["linear"]["peaks"]["displacement"]
b = json.load(open("out_one/summary.json"))["linear"]["peaks"]["displacement"]
a, b = a[-1], [v for v in b if v is not None][-1]
print("top displacement peak %.15g and %.15g" % (a, b))
assert abs(a - b) <= 1e-9 * abs(a), (a, b)
PY
exit $fail
