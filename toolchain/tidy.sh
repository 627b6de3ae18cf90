#!/usr/bin/env bash
# clang-tidy (.clang-tidy: bugprone, performance, clang-analyzer) over every translation unit of
# core/, hal/ and firmware/ in a host build's compile_commands.json (default build/host, which
# toolchain/test.sh configures first). Exit status non-zero on any finding. core/qp's
# solver_core_avx2.cpp is skipped: it compiles solver_core_impl.h a second time (the host's AVX2
# copy, the same source as solver_core.cpp), so it would only double the analysis time.
#   toolchain/tidy.sh [build-dir]     HQPCTL_JOBS=N parallel runs (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/host}"
jobs="${HQPCTL_JOBS:-2}"
[ -f "${build}/compile_commands.json" ] || { echo "tidy: no ${build}/compile_commands.json" >&2; exit 2; }
files=$(python3 - "${build}/compile_commands.json" "$(pwd)" <<'PY'
import json, sys
root = sys.argv[2] + "/"
seen = set()
for e in json.load(open(sys.argv[1])):
    f = e["file"]
    rel = f[len(root):] if f.startswith(root) else None
    skip = rel == "core/qp/solver_core_avx2.cpp"
    if rel and not skip and rel.split("/")[0] in ("core", "hal", "firmware") and rel not in seen:
        seen.add(rel)
        print(rel)
PY
)
count=$(echo "${files}" | wc -l)
echo "clang-tidy: ${count} translation units of core/, hal/, firmware/ (${build})"
log="${build}/clang-tidy.log"
if echo "${files}" | xargs -P "${jobs}" -n 1 clang-tidy -p "${build}" --quiet > "${log}" 2>&1; then
  echo "clang-tidy: no findings"
else
  grep -E "(warning|error):" "${log}" | sort -u
  echo "clang-tidy: findings above (full log ${log})" >&2
  exit 1
fi
