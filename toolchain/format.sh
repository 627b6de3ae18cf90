#!/usr/bin/env bash
# clang-format (.clang-format) over every C/C++ source the repository tracks, except the
# generated robot descriptions (core/model/robots/*.h: their layout is mjcf2model's output, and
# model.generated_header_* compares them byte for byte with a fresh generation).
#   toolchain/format.sh           check: lists files that differ, exit status 1 if any
#   toolchain/format.sh --fix     rewrites them in place
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:---check}"
mapfile -t files < <(git ls-files '*.h' '*.hpp' '*.c' '*.cc' '*.cpp' | grep -v '^core/model/robots/')
case "${mode}" in
  --fix) clang-format -i "${files[@]}"; echo "clang-format: ${#files[@]} files formatted" ;;
  --check)
    bad=()
    for f in "${files[@]}"; do
      clang-format --dry-run --Werror "${f}" > /dev/null 2>&1 || bad+=("${f}")
    done
    if [ "${#bad[@]}" -ne 0 ]; then
      printf 'clang-format: not formatted: %s\n' "${bad[@]}"
      echo "clang-format: ${#bad[@]} of ${#files[@]} files differ; run toolchain/format.sh --fix" >&2
      exit 1
    fi
    echo "clang-format: ${#files[@]} files formatted" ;;
  *) echo "usage: toolchain/format.sh [--check|--fix]" >&2; exit 2 ;;
esac
