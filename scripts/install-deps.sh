#!/usr/bin/env bash
# Installs fqcheck's build and test dependencies from Debian packages (needs root; a no-op
# when everything is already installed).
set -euo pipefail
packages=(cmake ninja-build g++ libeigen3-dev libboost-dev libfmt-dev catch2
          libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
          python3 python3-jsonschema python3-numpy python3-pandas libxml2-utils
          pkgconf     # scripts/consumer-test.sh checks fqcheck.pc
          help2man groff-base man-db  # the man page (scripts/make-man.sh, check-man.sh)
          clang-format)  # the format check (scripts/check-format.sh)
# Fuzzing and scripts/ubsan.sh: clang and the compiler-rt of the same version (libFuzzer,
# sanitizer runtimes). With a clang++ on PATH, its major version picks libclang-rt-N-dev;
# without one, Debian's default clang and the libclang-rt-dev that goes with it.
if [ "${FQCHECK_FUZZ_DEPS:-0}" = 1 ]; then
  clang_major=""
  if command -v clang++ > /dev/null; then
    clang_major="$(clang++ --version | sed -n 's/.*clang version \([0-9][0-9]*\)\..*/\1/p' | head -n1)"
  fi
  if [ -n "$clang_major" ]; then
    packages+=("libclang-rt-$clang_major-dev")
  else
    packages+=(clang libclang-rt-dev)
  fi
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
if [ "$(id -u)" != 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}; run as root (sudo $0)" >&2
  exit 2
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
