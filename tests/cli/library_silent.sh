#!/usr/bin/env bash
# The library never prints, exits or aborts (STYLE.md, docs/robustness.md):
# libmhf.a imports none of the C library's printing, exit or abort entry
# points and never touches stdout or stderr, and no library source (src/, the
# library alone: the tool lives in cli/) calls them or uses assert.
set -u
: "${MHF:?}" "${SRC:?}"
lib="$(dirname "$MHF")/libmhf.a"
[ -f "$lib" ] || { echo "SKIP: no static library at $lib"; exit 77; }
command -v nm >/dev/null || { echo "SKIP: nm is not installed"; exit 77; }
fail=0
forbidden='^(printf|vprintf|fprintf|vfprintf|dprintf|puts|fputs|putchar|putc|fputc|perror|psignal|exit|_exit|_Exit|quick_exit|abort|__assert_fail|__assert_perror_fail|__printf_chk|__fprintf_chk|__vfprintf_chk|__vprintf_chk|stdout|stderr|err|errx|warn|warnx|raise|kill)$'
found=$(nm -u "$lib" | awk '{print $NF}' | sort -u | grep -E "$forbidden")
if [ -z "$found" ]; then
  echo "PASS: $lib imports no printing, exit or abort function"
else
  echo "FAIL: $lib imports: $found"; fail=1
fi
srcs=$(ls "$SRC"/src/*/*.c)
hits=$(grep -nE '\b(printf|fprintf|vfprintf|puts|fputs|putchar|perror|exit|_exit|abort|assert)[[:space:]]*\(|\bstd(err|out)\b|<assert\.h>' $srcs |
       grep -v 'snprintf\|vsnprintf' | grep -vE '^[^:]+:[0-9]+:\s*(/?\*|//)')
if [ -z "$hits" ]; then
  echo "PASS: no library source calls them ($(echo $srcs | wc -w) files)"
else
  echo "FAIL: library sources that print, exit or abort:"; echo "$hits"; fail=1
fi
exit $fail
