#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz and runs each for a bounded time.
#   fuzz/run.sh                 # 30 s per target
#   FUZZ_SECONDS=300 fuzz/run.sh
#   FUZZ_TARGETS="fuzz_cli_args" fuzz/run.sh   # some targets only
# Needs the Debian packages clang and libclang-rt-14-dev. Exit status != 0 when a target
# finds a crash, a sanitizer error, a leak or a timeout (artifacts in build-fuzz/artifacts/).
# fuzz_cli_args runs the command line in-process from a private folder under /tmp (see the
# target's header): corpus and artifact paths are absolute for that reason.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FQCHECK_FUZZ_BUILD:-$root/build-fuzz}"
seconds="${FUZZ_SECONDS:-30}"
jobs="${JOBS:-2}"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"

CXX=clang++ cmake -S "$root" -B "$build" -G Ninja \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFQCHECK_FUZZ=ON -DBUILD_TESTING=OFF -DFQCHECK_WERROR=OFF \
  -DCMAKE_CXX_FLAGS="$flags" >/dev/null
targets=(${FUZZ_TARGETS:-fuzz_csv fuzz_trace_description fuzz_case_criteria fuzz_recorded fuzz_cli_args})
cmake --build "$build" --target "${targets[@]}" -j"$jobs"

status=0
for t in "${targets[@]}"; do
  work="$build/corpus/$t"
  artifacts="$build/artifacts/$t/"
  mkdir -p "$work" "$artifacts"
  echo "== $t: ${seconds} s"
  if ! "$build/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts" \
      "$work" "$root/fuzz/corpus/$t"; then
    echo "== $t FAILED (see $artifacts)"
    status=1
  fi
done
exit $status
