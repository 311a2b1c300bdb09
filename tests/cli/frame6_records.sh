#!/usr/bin/env bash
# MODEL.md 6.2 through the CLI with the shared El Centro record: S of Case III
# from `mhf show --json` equals the printed matrix to 4 significant digits;
# Cases I-III run; more damping gives a smaller roof peak.
set -eu
: "${MHF:?}" "${SRC:?}" "${SCRATCH:?}" "${RECORDS:?}"
if [ ! -d "$RECORDS" ]; then echo "SKIP: $RECORDS is absent"; exit 77; fi
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"
"$MHF" show "$SRC/cases/frame6/case3.yaml" --json --records "$RECORDS" >"$SCRATCH/show.json"
for c in 1 2 3; do
  "$MHF" run "$SRC/cases/frame6/case$c.yaml" --records "$RECORDS" -o "$SCRATCH/case$c" >/dev/null
done
python3 - "$SCRATCH" <<'PY'
import json, sys
d = sys.argv[1]
s = json.load(open(d + "/show.json"))
S = s["S"]
want = {(0,0): 292.5, (5,5): 157.65}
for i in range(1, 5): want[(i, i)] = 315.3
for i in range(5): want[(i, i+1)] = want[(i+1, i)] = -157.65
fails = 0
for i in range(6):
    for j in range(6):
        w = want.get((i, j), 0.0)
        ok = abs(S[i][j] - w) <= 5e-4 * abs(w) if w else S[i][j] == 0
        if not ok:
            print("FAIL: S[%d][%d] = %r, want %r" % (i, j, S[i][j], w)); fails += 1
print(("PASS" if not fails else "FAIL") + ": Case III S equals MODEL.md 6.2 to 4 significant digits")
for k in ("n", "periods", "M", "K", "C", "S", "zeta_inherent", "zeta_equivalent", "alpha_modal"):
    if k not in s: print("FAIL: show --json lacks " + k); fails += 1
if any(abs(z - 0.005) > 1e-12 for z in s["zeta_inherent"]):
    print("FAIL: inherent ratios are not 0.5 %"); fails += 1
roof = [json.load(open("%s/case%d/summary.json" % (d, c)))["linear"]["peaks"]["displacement"][5] for c in (1, 2, 3)]
print("roof peaks (linear) I, II, III:", roof)
if not (roof[0] > roof[1] > roof[2] > 0): print("FAIL: roof peaks do not fall with the gain"); fails += 1
else: print("PASS: roof peaks fall with the gain")
print("%d passed, %d failed" % (0 if fails else 1, fails))
sys.exit(1 if fails else 0)
PY
