#!/usr/bin/env bash
# Builds tests/consumer against an installed fqcheck, runs it from / and checks what it prints:
# the installed case and criteria found by name, and the MC-135 Cruise 1 basic Dutch-roll root
# of Appendix D (the values tests/golden/test_mc135_airframe.cpp asserts).
#   tests/consumer/run.sh [--install-build BUILD] [--pkg-config] [--relocate] PREFIX WORK [CMAKE_ARG...]
#     --install-build BUILD  first install the build tree BUILD into PREFIX (emptied first)
#     --pkg-config           also compile main.cpp with the flags of PREFIX's fqcheck.pc
#     --relocate             then move PREFIX, put the consumer in its bin/ and check that the
#                            data is found relative to the executable (needs FQCHECK_DATA_DIR unset)
# The data is expected in $FQCHECK_DATA_DIR if set, else in PREFIX/share/fqcheck.
# WORK (the consumer's build directory) is emptied first. Extra arguments go to cmake.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
install_build="" pkgconfig=0 relocate=0
while [ $# -gt 0 ]; do
  case "$1" in
    --install-build) install_build="$2"; shift 2 ;;
    --pkg-config) pkgconfig=1; shift ;;
    --relocate) relocate=1; shift ;;
    *) break ;;
  esac
done
if [ $# -lt 2 ]; then
  echo "usage: $0 [--install-build BUILD] [--pkg-config] [--relocate] PREFIX WORK [CMAKE_ARG...]" >&2
  exit 2
fi
prefix="$1" work="$2"
shift 2
for d in "$prefix" "$work"; do
  case "$d" in /?*) ;; *) echo "consumer: $d: need an absolute path other than /" >&2; exit 2 ;; esac
done
fail() { echo "consumer: FAIL: $*" >&2; exit 1; }

if [ -n "$install_build" ]; then
  rm -rf "$prefix"
  cmake --install "$install_build" --prefix "$prefix" > /dev/null
fi
[ -f "$prefix/share/fqcheck/cases/mc135.toml" ] || fail "$prefix/share/fqcheck/cases/mc135.toml not installed"
[ -f "$prefix/share/fqcheck/criteria/mil-f-8785c.toml" ] || fail "criteria not installed in $prefix/share/fqcheck"

rm -rf "$work"
cmake -S "$here" -B "$work" -DCMAKE_PREFIX_PATH="$prefix" "$@" > "$work.configure.log" 2>&1 ||
  { cat "$work.configure.log" >&2; fail "configuring the consumer"; }
grep "fqcheck .* in " "$work.configure.log" || true
cmake --build "$work" -j"${JOBS:-$(nproc)}"

# check LABEL OUTPUT DATA_DIR: the lines main.cpp prints.
check() {
  local label="$1" out="$2" data
  data="$(realpath "$3")"
  local case_line criteria_line
  case_line="$(sed -n 's/^case: //p' <<<"$out")"
  criteria_line="$(sed -n 's/^criteria: //p' <<<"$out")"
  [ "$(realpath "$case_line")" = "$data/cases/mc135.toml" ] ||
    fail "$label: case found at '$case_line', expected $data/cases/mc135.toml"
  [ "$(realpath "${criteria_line% (*}")" = "$data/criteria/mil-f-8785c.toml" ] ||
    fail "$label: criteria found at '$criteria_line', expected $data/criteria/mil-f-8785c.toml"
  [ "${criteria_line##* (}" = "MIL-F-8785C)" ] || fail "$label: criteria spec: '$criteria_line'"
  # Appendix D, Cruise 1 basic airframe: ZDR 0.010615, WDR 0.890176, WDDR 0.890125 (within
  # 1e-5 absolute on zeta, 0.1 % on the frequencies, as the golden test).
  awk -v label="$label" '
    /^dutch_roll:/ {
      found = 1; sigma = $3; wd = $5; wn = $7; zeta = $9
      bad = ""
      if (zeta < 0.010615 - 1e-5 || zeta > 0.010615 + 1e-5) bad = bad " zeta"
      if (wn < 0.890176 * 0.999 || wn > 0.890176 * 1.001) bad = bad " omega_n"
      if (wd < 0.890125 * 0.999 || wd > 0.890125 * 1.001) bad = bad " omega_d"
      if (sigma >= 0) bad = bad " sigma"
      if (bad != "") { print "consumer: FAIL: " label ": Dutch roll off Appendix D:" bad > "/dev/stderr"; exit 1 }
    }
    END { if (!found) { print "consumer: FAIL: " label ": no dutch_roll line" > "/dev/stderr"; exit 1 } }
  ' <<<"$out" || exit 1
  echo "consumer: $label: ok"
}

expected_data="${FQCHECK_DATA_DIR:-$prefix/share/fqcheck}"
out="$(cd / && "$work/fqcheck_consumer")" || fail "fqcheck_consumer exited with $?"
echo "$out"
check "cmake package" "$out" "$expected_data"

if [ "$pkgconfig" = 1 ]; then
  pc="$(find "$prefix" -name fqcheck.pc -print -quit)"
  [ -n "$pc" ] || fail "no fqcheck.pc in $prefix"
  flags="$(PKG_CONFIG_PATH="$(dirname "$pc")" pkg-config --cflags --libs fqcheck)" ||
    fail "pkg-config --cflags --libs fqcheck"
  echo "consumer: pkg-config: $flags"
  # shellcheck disable=SC2086  # the flags are words
  "${CXX:-c++}" -std=c++20 -O2 "$here/main.cpp" -o "$work/fqcheck_consumer_pc" $flags
  out="$(cd / && "$work/fqcheck_consumer_pc")" || fail "fqcheck_consumer_pc exited with $?"
  check "pkg-config" "$out" "$expected_data"
fi

if [ "$relocate" = 1 ]; then
  [ -z "${FQCHECK_DATA_DIR:-}" ] || fail "--relocate needs FQCHECK_DATA_DIR unset"
  moved="$prefix.moved"
  rm -rf "$moved"
  mv "$prefix" "$moved"
  mkdir -p "$moved/bin"
  cp "$work/fqcheck_consumer" "$moved/bin/"
  out="$(cd / && "$moved/bin/fqcheck_consumer")" || fail "relocated fqcheck_consumer exited with $?"
  check "relocated prefix" "$out" "$moved/share/fqcheck"
  rm "$moved/bin/fqcheck_consumer"
  mv "$moved" "$prefix"
fi
