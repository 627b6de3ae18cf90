#!/usr/bin/env bash
# run_long.sh [BUILD_DIR] [RUNS] [TARGET...]
# The long run of tests/fuzz: each target (default: all) for RUNS executions (default 10^7),
# one after the other, at the lowest CPU priority (nice 19: the machine is shared), from the
# committed corpus (read only) plus the corpus of earlier long runs in
# BUILD_DIR/tests/fuzz/long/<target>/corpus. Per target it prints one table row:
#   | target | executions | seconds | exec/s | new corpus units | peak RSS MB | result |
# (result: "no finding" or the artifact libFuzzer wrote). The README's table is this output.
# BUILD_DIR defaults to build/fuzz (configure and build it first: cmake --preset fuzz &&
# cmake --build --preset fuzz). HQPCTL_FUZZ_LONG_MAX_SECONDS=S also stops each target after S
# seconds (libFuzzer -max_total_time; the row then shows fewer executions than RUNS).
# Exit status: non-zero if any target reported a finding.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "${here}/../.." && pwd)"
build="${1:-${root}/build/fuzz}"
runs="${2:-10000000}"
shift $(( $# > 2 ? 2 : $# )) || true
targets=("$@")
if [ "${#targets[@]}" -eq 0 ]; then targets=(mit odrive can_imu lockstep qp_json hqp_json mjcf); fi

status=0
echo "| target | executions | seconds | exec/s | new corpus units | peak RSS MB | result |"
echo "|---|---:|---:|---:|---:|---:|---|"
for t in "${targets[@]}"; do
  exe="${build}/bin/fuzz_${t}"
  work="${build}/tests/fuzz/long/${t}"
  [ -x "${exe}" ] || { echo "run_long.sh: ${exe} not built" >&2; exit 2; }
  start=$(date +%s)
  rc=0
  cap=()
  if [ -n "${HQPCTL_FUZZ_LONG_MAX_SECONDS:-}" ]; then cap=(-max_total_time="${HQPCTL_FUZZ_LONG_MAX_SECONDS}"); fi
  nice -n 19 "${here}/run_fuzz.sh" "${exe}" "${here}/corpus/${t}" "${work}" -runs="${runs}" "${cap[@]}" > /dev/null || rc=$?
  secs=$(( $(date +%s) - start ))
  log="${work}/log.txt"
  n=$(grep -E '^stat::number_of_executed_units:' "${log}" | awk '{print $2}' | tail -1)
  added=$(grep -E '^stat::new_units_added:' "${log}" | awk '{print $2}' | tail -1)
  rss=$(grep -E '^stat::peak_rss_mb:' "${log}" | awk '{print $2}' | tail -1)
  rate=$(( ${n:-0} / (secs > 0 ? secs : 1) ))
  result="no finding"
  if [ "${rc}" -ne 0 ]; then
    result="FINDING: $(grep -oE 'Test unit written to [^ ]+' "${log}" | tail -1 | sed 's/Test unit written to //')"
    status=1
  fi
  echo "| ${t} | ${n:-?} | ${secs} | ${rate} | ${added:-?} | ${rss:-?} | ${result} |"
done
exit "${status}"
