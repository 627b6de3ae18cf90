#!/usr/bin/env bash
# Builds and runs every test: host (unit, MuJoCo, vcan-in-UML), then the Cortex-M7 (double)
# and Cortex-M4F (float) images under QEMU, then the host tests again under AddressSanitizer +
# UndefinedBehaviorSanitizer (host-debug: Debug, asserts on, `-O1 -g1`: Eigen and MuJoCo loops
# at -O0 run about ten times slower under ASan, and line tables (-g1) instead of full debug
# information keep the -O1 compile as cheap as a -O0 -g one; vcan-in-UML skipped there: ASan
# cannot map its shadow memory inside UML), then the fuzz targets' smoke run (preset fuzz, clang + libFuzzer: each
# target HQPCTL_FUZZ_SMOKE_SECONDS = 12 s from its seed corpus, see tests/fuzz/README.md).
# Static checks come first and after the host build: toolchain/format.sh --check (clang-format,
# every tracked C/C++ file) and toolchain/tidy.sh (clang-tidy over core/, hal/, firmware/ with the
# host build's compile_commands.json).
# Exit status is non-zero if anything failed.
set -euo pipefail
cd "$(dirname "$0")/.."

jobs="${HQPCTL_JOBS:-2}"
status=0
mkdir -p build
echo "=== clang-format"
./toolchain/format.sh --check || status=1
for preset in host cortex-m7 cortex-m4f host-debug fuzz; do
  echo "=== ${preset}: configure, build, test"
  cmake --preset "${preset}" > "build/${preset}.configure.log" 2>&1 \
    || { cat "build/${preset}.configure.log"; exit 1; }
  cmake --build --preset "${preset}" -j "${jobs}"
  ctest --preset "${preset}" --no-tests=ignore -j "${jobs}" || status=1
  if [ "${preset}" = host ]; then
    echo "=== clang-tidy"
    ./toolchain/tidy.sh build/host || status=1
  fi
done
exit "${status}"
