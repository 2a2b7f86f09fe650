#!/usr/bin/env bash
# Installs fqcheck's build and test dependencies from Debian packages (needs root; a no-op
# when everything is already installed).
set -euo pipefail
packages=(cmake ninja-build g++ libeigen3-dev libboost-dev libfmt-dev catch2
          libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
          python3 python3-jsonschema libxml2-utils)
if [ "${FQCHECK_FUZZ_DEPS:-0}" = 1 ]; then packages+=(clang libclang-rt-14-dev); fi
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
