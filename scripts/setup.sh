#!/usr/bin/env bash
# Quick start, first command: install the dependencies, build the fqcheck program (only that:
# the test programs are built by scripts/test.sh) and run the main job,
# the MC-135 compliance check against MIL-F-8785A as applied in the thesis. It writes the
# Markdown reports to reports/mc135/ and JSON / JUnit results to build/results/.
# The check's own verdicts (some MC-135 configurations fail requirements: exit status 1 of
# `fqcheck check`) are reported, not treated as a setup failure; bad input (2) is.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
# Configured with the tests (scripts/test.sh reuses this build directory and builds the rest),
# but only the program the main job runs is built here.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build --target fqcheck -j"$(nproc)"
status=0
./build/fqcheck check cases/mc135.toml --criteria criteria/mil-f-8785a.toml --out reports \
  --json build/results/mc135.json --junit build/results/mc135-junit.xml || status=$?
case $status in
  0) echo "setup: done; every requirement passes" ;;
  1) echo "setup: done; reports in reports/mc135/ (some requirements fail or are indeterminate: see the reports)" ;;
  *) echo "setup: fqcheck check failed with status $status" >&2; exit "$status" ;;
esac
