#!/bin/bash
# side_by_side.sh OLD NEW [PAIRS] -- CMD ARGS...: time two mhf binaries
# alternately (old, new, old, new, ...) on the same command, PAIRS pairs
# (default 21), and print each one's median wall time in ms and new/old.
# Running them in turn lets a drift of the host's speed meet both.
set -eu
old=$1 new=$2 pairs=21
shift 2
if [ "${1:-}" != "--" ]; then pairs=$1; shift; fi
[ "${1:-}" = "--" ] && shift
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for ((i = 0; i < pairs + 1; i++)); do
  for b in old new; do
    bin=$old; [ $b = new ] && bin=$new
    t0=$(date +%s%N)
    "$bin" "$@" -o "$out/$b" >/dev/null 2>&1
    t1=$(date +%s%N)
    [ $i -gt 0 ] && echo $(( (t1 - t0) / 1000 )) >>"$out/$b.us" # the first pair warms up
  done
done
med() { sort -n "$1" | awk '{a[NR]=$1} END {print a[int((NR+1)/2)] / 1000}'; }
mo=$(med "$out/old.us") mn=$(med "$out/new.us")
awk -v o="$mo" -v n="$mn" -v p="$pairs" 'BEGIN {printf "old %.2f ms, new %.2f ms, new/old %.3f (%d pairs, medians)\n", o, n, n / o, p}'
