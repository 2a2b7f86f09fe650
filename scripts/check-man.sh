#!/usr/bin/env bash
# Checks the generated fqcheck(1): it renders without groff warnings, and it has a subsection
# for every command the program's help lists and every option of each command.
# Usage: scripts/check-man.sh FQCHECK_BINARY PAGE.1
set -euo pipefail
bin="$1"
page="$2"
[ -s "$page" ] || { echo "check-man: '$page' is missing or empty" >&2; exit 1; }
warnings="$(groff -man -ww -z "$page" 2>&1 || true)"
[ -z "$warnings" ] || { echo "check-man: groff warnings:" >&2; echo "$warnings" >&2; exit 1; }
text="$(MANWIDTH=200 man -l "$page" 2>/dev/null || groff -man -Tutf8 "$page")"
commands="$("$bin" --help | sed -n '/^Subcommands:/,/^$/p' | sed -n 's/^  \([a-z][a-z-]*\) .*/\1/p')"
status=0
for c in $commands; do
  grep -q "^\.SS $c\$" "$page" || { echo "check-man: no subsection for '$c'" >&2; status=1; }
  for opt in $("$bin" "$c" --help | grep -o -- '--[a-z][a-z-]*' | sort -u); do
    grep -q -- "$opt" <<< "$text" || { echo "check-man: '$c $opt' not in the page" >&2; status=1; }
  done
done
[ -n "$commands" ] || { echo "check-man: no commands in '$bin --help'" >&2; status=1; }
exit $status
