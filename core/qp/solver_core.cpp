// SolverCore<T>: the baseline copy of the algorithm (I = 0), the public entry points and the
// explicit instantiations for float and double. The algorithm itself: solver_core_impl.h.
#include "core/qp/solver_core_impl.h"

namespace hqpctl::qp {

#if HQPCTL_QP_HOST_SIMD
namespace {
// Read on every solve; written only by set_host_simd (tests, A/B benchmarks).
bool g_host_simd_enabled = true;
}  // namespace

void set_host_simd(bool enabled) { g_host_simd_enabled = enabled; }
bool host_simd_active() { return g_host_simd_enabled && __builtin_cpu_supports("avx2"); }

// Defined in solver_core_avx2.cpp only: without these declarations this file would
// instantiate a baseline-compiled I = 1 copy too, and the linker could keep that one.
extern template Status SolverCore<float>::solve_impl<1>(const ProblemView<float>&, const Options&, Matrices);
extern template Status SolverCore<double>::solve_impl<1>(const ProblemView<double>&, const Options&, Matrices);

// The AVX2 copy (solver_core_avx2.cpp) when the CPU has it. The working set and the factor
// are data members, shared by both copies, so a solve may switch copies at any time.
template <typename T>
Status SolverCore<T>::solve(const ProblemView<T>& p, const Options& opt, Matrices matrices) {
  if (host_simd_active()) return solve_impl<1>(p, opt, matrices);
  return solve_impl<0>(p, opt, matrices);
}
#else
void set_host_simd(bool) {}
bool host_simd_active() { return false; }

template <typename T>
Status SolverCore<T>::solve(const ProblemView<T>& p, const Options& opt, Matrices matrices) {
  return solve_impl<0>(p, opt, matrices);
}
#endif

template class SolverCore<float>;
template class SolverCore<double>;

}  // namespace hqpctl::qp
