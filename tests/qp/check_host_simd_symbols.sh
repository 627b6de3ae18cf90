#!/bin/sh
# check_host_simd_symbols.sh NM "OBJ;OBJ;..." — the object files of hqpctl_qp.
# solver_core_avx2.o (compiled with -mavx2) may define, with external linkage, only the I = 1
# algorithm members and the linalg::avx2 kernels; every other object must define none of them.
# A shared (weak) symbol defined on both sides would let the linker keep the AVX2 body for
# baseline callers: a crash on a CPU without AVX2 that no test on an AVX2 machine would see.
# Local symbols (lower-case nm types: anonymous-namespace helpers and constants, clones) are
# private to their object and cannot be picked for another, so they are not checked. In
# builds without the AVX2 copy (unoptimized, HQPCTL_QP_NO_HOST_SIMD) the object defines none.
nm_tool=$1
objs=$(echo "$2" | tr ';' ' ')
status=0
seen_avx2=0
for o in $objs; do
  defs=$("$nm_tool" -C --defined-only "$o" | awk '$2 ~ /^[TWVuBDRvw]$/' | grep -v ' \.L' | cut -c20-)
  case "$o" in
    *solver_core_avx2*)
      seen_avx2=1
      bad=$(echo "$defs" | grep -v '^$' | grep -v '<1>' | grep -v 'hqpctl::linalg::avx2::')
      count=$(echo "$defs" | grep -c '<1>')
      echo "$o: $count I = 1 definitions"
      [ "$count" -gt 0 ] || echo "  no AVX2 copy in this build (unoptimized or disabled)"
      ;;
    *)
      bad=$(echo "$defs" | grep -e '<1>' -e 'hqpctl::linalg::avx2::')
      ;;
  esac
  if [ -n "$bad" ]; then
    echo "$o defines symbols it must not:"
    echo "$bad"
    status=1
  fi
done
echo "objects checked; AVX2 object present: $seen_avx2"
exit $status
