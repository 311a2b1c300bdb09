#!/usr/bin/env bash
# libmhf.so exports exactly the public API: every function declared in
# include/mhf/*.h (each carries MHF_API) and no internal mhf__ symbol.
set -u
: "${MHF:?}" "${SRC:?}"
lib="$(dirname "$MHF")/libmhf.so"
[ -f "$lib" ] || { echo "SKIP: no shared library at $lib"; exit 77; }
command -v nm >/dev/null || { echo "SKIP: nm is not installed"; exit 77; }
fail=0
exported=$(nm -D --defined-only "$lib" | awk '$2 == "T" {print $3}' | sort -u)
declared=$(sed -n 's/^MHF_API .*[ *]\(mhf_[A-Za-z0-9_]*\)(.*/\1/p' "$SRC"/include/mhf/*.h | sort -u)
unmarked=$(grep -hE '^[a-z][a-z_ ]*[ *]mhf_[A-Za-z0-9_]+\(' "$SRC"/include/mhf/*.h | grep -v '^typedef' || true)
if [ -n "$unmarked" ]; then
  echo "FAIL: public declarations without MHF_API:"; echo "$unmarked"; fail=1
fi
missing=$(comm -13 <(echo "$exported") <(echo "$declared"))
if [ -n "$missing" ]; then
  echo "FAIL: declared but not exported: $missing"; fail=1
fi
internal=$(echo "$exported" | grep '^mhf__' || true)
extra=$(comm -23 <(echo "$exported") <(echo "$declared") | grep -v '^_' || true)
if [ -n "$internal" ]; then
  echo "FAIL: internal symbols exported: $internal"; fail=1
fi
if [ -n "$extra" ]; then
  echo "FAIL: exported but not declared in include/mhf: $extra"; fail=1
fi
[ $fail = 0 ] && echo "PASS: libmhf.so exports the $(echo "$declared" | wc -l) public functions and nothing else"
exit $fail
