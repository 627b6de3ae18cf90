// The AVX2 copy of SolverCore's algorithm members (I = 1) for x86-64 hosts; this file is
// compiled with -mavx2 (core/qp/CMakeLists.txt) and only on such hosts.
//
// Why it is safe to mix with the baseline copy in one program:
// - every function compiled here has its own symbol: the algorithm members carry I = 1, the
//   vector kernels live in linalg::avx2 (HQPCTL_LINALG_ISA), helpers in an anonymous
//   namespace; the class's other members are not instantiated here (extern template in
//   solver_core.h). tests/qp's host_simd_symbols test checks the object file for any other
//   definition, so the linker can never pick an AVX2 body for baseline code;
// - only "avx2", not "fma": without FMA instructions the compiler cannot contract a * b + c,
//   and it never reorders a sum (no -ffast-math), so both copies compute the same bits
//   (tests/qp/test_host_simd.cpp compares them bit for bit on random and Maros-Meszaros QPs).
#define HQPCTL_LINALG_ISA avx2
#include "core/qp/solver_core_impl.h"

#if HQPCTL_QP_HOST_SIMD && defined(__AVX2__)
namespace hqpctl::qp {
template Status SolverCore<float>::solve_impl<1>(const ProblemView<float>&, const Options&, Matrices);
template Status SolverCore<double>::solve_impl<1>(const ProblemView<double>&, const Options&, Matrices);
}  // namespace hqpctl::qp
#endif
