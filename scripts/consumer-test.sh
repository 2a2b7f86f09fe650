#!/usr/bin/env bash
# Packaging check: configure, build and install fqcheck (Release, tests and benchmarks off) in a
# build directory of its own into a temporary prefix, then build tests/consumer against the
# installed package (CMake config and pkg-config), run it from / and check its output: the
# installed MC-135 case and MIL-F-8785C criteria found by name, the Cruise 1 Dutch-roll root
# of Appendix D. Finally the prefix is moved and the data found relative to the executable.
#   ./scripts/consumer-test.sh
#   FQCHECK_CONSUMER_BUILD=/path ./scripts/consumer-test.sh   # build dir (default build-consumer)
# The temporary prefix is removed at the end; the build directory is kept (ccache-like reuse).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FQCHECK_CONSUMER_BUILD:-$root/build-consumer}"
jobs="${JOBS:-$(nproc)}"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/fqcheck-consumer.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
start=$SECONDS

# The prefix is compiled in (criteria/locate.hpp looks in <prefix>/share/fqcheck): configure
# with it rather than `cmake --install --prefix`. The data directory variable would hide a
# wrong compiled-in path, so it is unset.
unset FQCHECK_DATA_DIR
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
  -DFQCHECK_TESTS=OFF -DFQCHECK_BENCH=OFF > /dev/null
cmake --build "$build" -j"$jobs"
cmake --install "$build" > /dev/null
echo "consumer-test: fqcheck built and installed in $((SECONDS - start)) s"

[ -x "$prefix/bin/fqcheck" ] || { echo "consumer-test: FAIL: $prefix/bin/fqcheck not installed" >&2; exit 1; }
"$prefix/bin/fqcheck" --version
# The installed program finds its criteria and cases by name from any directory (exit 0 or 1:
# the MC-135's basic airframes fail requirements; 2 would be "cannot find").
set +e
(cd / && env -u FQCHECK_DATA_DIR "$prefix/bin/fqcheck" check mc135 --criteria mil-f-8785c --quiet)
status=$?
set -e
if [ "$status" -ne 0 ] && [ "$status" -ne 1 ]; then
  echo "consumer-test: FAIL: 'fqcheck check mc135 --criteria mil-f-8785c' from / exited $status" >&2
  exit 1
fi
if [ -d "$prefix/include/fqcheck/io/internal" ]; then
  echo "consumer-test: FAIL: the io area's internal headers are installed" >&2
  exit 1
fi

JOBS="$jobs" "$root/tests/consumer/run.sh" --pkg-config --relocate "$prefix" "$tmp/consumer" \
  -G Ninja -DCMAKE_BUILD_TYPE=Release
echo "consumer-test: passed in $((SECONDS - start)) s"
