#!/usr/bin/env bash
# vcan_suite.sh RUNNER CHECKS_BINARY
# One vcan boot for everything: runs CHECKS_BINARY through the vcan runner (natively or in
# User-Mode Linux) and, only if every check passed, has the inner shell exit 42. Getting 42
# back proves the runner carries the inner exit code out of the guest (linux.uml's own status
# does not); 0 would mean the code was lost. Exit: 0 pass, 77 skip (from the runner), else fail.
set -uo pipefail
runner="$1"
checks="$2"
"${runner}" bash -c '"$1" && exit 42' vcan_suite "${checks}"
rc=$?
case "${rc}" in
  42) echo "vcan suite: all checks passed; the runner returned the inner exit code 42"; exit 0 ;;
  77) exit 77 ;;
  0) echo "FAILED: runner returned 0 instead of the inner exit code 42" >&2; exit 1 ;;
  *) echo "FAILED: vcan checks/runner returned ${rc}" >&2; exit "${rc}" ;;
esac
