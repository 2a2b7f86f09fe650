#!/usr/bin/env bash
# The whole test suite built with gcc and AddressSanitizer + UndefinedBehaviorSanitizer (and
# LeakSanitizer, part of ASan), every report fatal.
#   ./scripts/asan.sh            # build in build-asan, run CTest
# Needs only the build dependencies (gcc ships libasan and libubsan). Under ASan the
# fault-injection tests run without their `ulimit -v` (ASan reserves terabytes of shadow
# address space) and the out-of-memory test is skipped: both detect ASan at compile time
# (__SANITIZE_ADDRESS__). Their 10-s time limits stay.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FQCHECK_ASAN_BUILD:-$root/build-asan}"
jobs="${JOBS:-$(nproc)}"
flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
CXX=g++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=g++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFQCHECK_WERROR=OFF -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null
cmake --build "$build" -j"$jobs"
# Every report aborts (SIGABRT) rather than exiting with status 1, which a CLI test could take
# for `fqcheck check`'s failed gate; leaks are reported at exit (LeakSanitizer).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:abort_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
ctest --test-dir "$build" --output-on-failure -j"$jobs"
