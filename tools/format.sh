#!/usr/bin/env bash
# The tree's C sources in the style of .clang-format (issue 18):
#   tools/format.sh          check (clang-format --dry-run -Werror): exit 1 on any difference
#   tools/format.sh --fix    rewrite the files in place
# Generated tables (src/base/pow10_table.h, tools/gen_pow10.py) are left as made.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v clang-format >/dev/null || { echo "format: clang-format is not installed" >&2; exit 2; }
mapfile -t files < <(git ls-files 'src/*.c' 'src/*.h' 'cli/*.c' 'cli/*.h' 'include/*.h' \
  'tests/*.c' 'tests/*.h' 'python/*.c' 'examples/*.c' 'bench/*.c' | grep -v '^src/base/pow10_table.h$')
if [ "${1:-}" = --fix ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
clang-format --dry-run -Werror "${files[@]}"
echo "format: ${#files[@]} files in the style of .clang-format"
