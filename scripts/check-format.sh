#!/usr/bin/env bash
# Checks that every C++ file of the repository is formatted as .clang-format says (clang-format
# --dry-run --Werror). Fix with: scripts/check-format.sh --fix
# Usage: scripts/check-format.sh [CLANG_FORMAT] | --fix
set -euo pipefail
cd "$(dirname "$0")/.."
fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; shift; fi
clang_format="${1:-clang-format}"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null ||
                     find app bench fuzz include src tests -name '*.[ch]pp')
if [ ${#files[@]} -eq 0 ]; then
  mapfile -t files < <(find app bench fuzz include src tests -name '*.cpp' -o -name '*.hpp')
fi
if [ $fix = 1 ]; then
  "$clang_format" -i "${files[@]}"
  exit 0
fi
"$clang_format" --dry-run --Werror "${files[@]}"
echo "check-format: ${#files[@]} files clean ($("$clang_format" --version | head -n1))"
