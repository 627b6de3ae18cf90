#!/usr/bin/env bash
# run_fuzz.sh EXE CORPUS WORK [libFuzzer options...]
# Runs one fuzz target from the committed seed corpus CORPUS (only read: new inputs go to
# WORK/corpus), writes crash/timeout inputs to WORK/artifacts/ and the log to WORK/log.txt.
# Uses tests/fuzz/dict/<name>.dict when it exists (<name>: EXE without the fuzz_ prefix).
# Exit status: libFuzzer's (0: no property violated, no sanitizer report).
set -euo pipefail
exe="$1"; corpus="$2"; work="$3"; shift 3
name="$(basename "${exe}")"; name="${name#fuzz_}"
dict="$(dirname "$0")/dict/${name}.dict"
mkdir -p "${work}/corpus" "${work}/artifacts"
args=(-artifact_prefix="${work}/artifacts/" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048)
if [ -f "${dict}" ]; then args+=(-dict="${dict}"); fi
set +e
"${exe}" "${args[@]}" "$@" "${work}/corpus" "${corpus}" > "${work}/log.txt" 2>&1
rc=$?
set -e
# The summary (and on failure the report) for ctest's output.
grep -E "^(#[0-9]+ *DONE|stat::|Done [0-9]+ runs|INFO: seed corpus|==[0-9]+==ERROR|FUZZ_CHECK|SUMMARY|artifact_prefix|Test unit written)" \
  "${work}/log.txt" | tail -n 40 || true
if [ "${rc}" -ne 0 ]; then tail -n 60 "${work}/log.txt"; fi
exit "${rc}"
