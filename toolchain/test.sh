#!/usr/bin/env bash
# Builds and runs every test: host (unit, MuJoCo, vcan-in-UML), then the Cortex-M7 (double)
# and Cortex-M4F (float) images under QEMU, then the host tests again under AddressSanitizer +
# UndefinedBehaviorSanitizer (host-debug: Debug, asserts on, at -O1 — Eigen and MuJoCo loops at -O0
# run about ten times slower under ASan; vcan-in-UML skipped there: ASan cannot map its shadow
# memory inside UML), then the fuzz targets' smoke run (preset fuzz, clang + libFuzzer: each
# target HQPCTL_FUZZ_SMOKE_SECONDS = 20 s from its seed corpus, see tests/fuzz/README.md).
# Exit status is non-zero if anything failed.
set -euo pipefail
cd "$(dirname "$0")/.."

jobs="${HQPCTL_JOBS:-2}"
status=0
mkdir -p build
for preset in host cortex-m7 cortex-m4f host-debug fuzz; do
  echo "=== ${preset}: configure, build, test"
  cmake --preset "${preset}" > "build/${preset}.configure.log" 2>&1 \
    || { cat "build/${preset}.configure.log"; exit 1; }
  cmake --build --preset "${preset}" -j "${jobs}"
  ctest --preset "${preset}" --no-tests=ignore -j "${jobs}" || status=1
done
exit "${status}"
