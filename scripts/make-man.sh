#!/usr/bin/env bash
# Generates the fqcheck(1) man page from the program's own help (help2man, Debian package
# help2man): the synopsis, description and options from `fqcheck --help` and `--version`, one
# subsection per command from `fqcheck COMMAND --help` (the command list is read from the
# help, not written here), and the exit statuses, files and sources below.
# Usage: scripts/make-man.sh FQCHECK_BINARY OUTPUT.1
set -euo pipefail
bin="$1"
out="$2"
command -v help2man > /dev/null || { echo "make-man: help2man not found (apt-get install help2man)" >&2; exit 2; }
include="$(mktemp)"
trap 'rm -f "$include"' EXIT

# Roff-safe verbatim text: backslashes escaped, lines that start with '.' or "'" protected.
verbatim() { sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"; }
# The command names: the lines under "Subcommands:" up to the next blank line.
commands="$("$bin" --help | sed -n '/^Subcommands:/,/^$/p' | sed -n 's/^  \([a-z][a-z-]*\) .*/\1/p')"
[ -n "$commands" ] || { echo "make-man: no commands found in '$bin --help'" >&2; exit 3; }

{
  echo "[COMMANDS]"
  for c in $commands; do
    echo ".SS $c"
    echo ".nf"
    # The usage line names the binary as it was called; the page names it fqcheck.
    "$bin" "$c" --help | sed -e "s|^Usage: [^ ]*fqcheck|Usage: fqcheck|" \
      -e '/^fqcheck help COMMAND/d' -e '/^Exit status:/d' | verbatim
    echo ".fi"
  done
  cat <<'ROFF'
[EXIT STATUS]
.TP
.B 0
success: every gated requirement passes (or the command has no verdicts)
.TP
.B 1
a gated requirement fails or is indeterminate (and, with \-\-gate\-on\-disagreement, a reading
disagrees with its cross-check); analyze found no maneuver
.TP
.B 2
usage or input error: the message names the file, line, column and key, or the option
.TP
.B 3
internal or numerical failure, or out of memory (please report it)
[FILES]
.TP
.I share/fqcheck/criteria/*.toml
the shipped criteria files (mil\-f\-8785a, mil\-f\-8785c), found by name with \-\-criteria
.TP
.I share/fqcheck/cases/*.toml
the shipped cases (mc135, navion, b747), found by name
.PP
FQCHECK_DATA_DIR overrides the folder searched for both.
[SEE ALSO]
The documentation in share/doc/fqcheck and the repository's docs/ folder: case-format.md,
criteria-format.md, trace-format.md, measurements.md, grading-basis.md, results-format.md.
[SOURCES]
The measurements follow Chapter III of L. L. Gamble and W. L. Smith, "Improved Dutch Roll
Stability Augmentation System for a Modified C\-135B Aircraft", M.S. thesis GGC/EE/70\-8, Air
Force Institute of Technology, June 1970; the requirements are MIL\-F\-8785A (as the thesis
applied it) and MIL\-F\-8785C (5 November 1980).
ROFF
} > "$include"

help2man --no-info --section 1 --source "fqcheck" --manual "User Commands" \
  --name "lateral-directional flying-qualities checks against MIL-F-8785A and MIL-F-8785C" \
  --include "$include" --output "$out.tmp" "$bin"
mv "$out.tmp" "$out"
