#pragma once
// Discretization and linearization of a NonlinearModel, size-erased (compiled once per scalar):
//   x_{k+1} = F(x_k, u_k)               Euler (the slides': x + dt f(x, u)) or classic RK4
//   A = dF/dx, B = dF/du at (x_bar, u_bar)
// With the model's Jacobians, the derivatives of the RK4 step follow by the chain rule through
// its four stages (exact for the discrete map); without them, by central differences of F
// (step sqrt(eps) max(1, |v|) scaled to the variable, error O(h^2)).
#include <cstdint>

#include "core/mpc/nonlinear_model.h"

namespace hqpctl::mpc {

enum class Discretization : std::uint8_t {
  kEuler = 0,  ///< x + dt f(x, u) (the slides' linearized DT model)
  kRk4 = 1,    ///< classic fourth-order Runge-Kutta over one step dt
};

/// Scalars of the discretizer's scratch for nx, nu (capacities).
constexpr int discretize_scratch_size(int nx, int nu) {
  return 4 * nx * (nx + nu) + nx * nx + nx * nu + 10 * nx + 2 * nu;
}

template <typename T>
class Discretizer {
 public:
  /// scratch: discretize_scratch_size(nx_max, nu_max) scalars owned by the caller.
  Discretizer(T* scratch, int nx_max, int nu_max) : w_(scratch), nx_max_(nx_max), nu_max_(nu_max) {}

  /// False if the model's sizes exceed the capacities or are not positive.
  bool fits(const NonlinearModel<T>& m) const {
    return m.num_states() >= 1 && m.num_states() <= nx_max_ && m.num_inputs() >= 1 && m.num_inputs() <= nu_max_;
  }

  /// x_next = F(x, u).
  void step(const NonlinearModel<T>& m, Discretization d, T dt, const T* x, const T* u, T* x_next);

  /// A = dF/dx (ld lda), B = dF/du (ld ldb) at (x, u); also F(x, u) in x_next (may be null).
  /// Returns true when the model's Jacobians were used (false: central differences).
  bool linearize(const NonlinearModel<T>& m, Discretization d, T dt, const T* x, const T* u, T* A, int lda, T* B,
                 int ldb, T* x_next);

 private:
  void numeric(const NonlinearModel<T>& m, Discretization d, T dt, const T* x, const T* u, T* A, int lda, T* B,
               int ldb);
  void rk4_chain(const NonlinearModel<T>& m, T dt, const T* x, const T* u, T* A, int lda, T* B, int ldb);
  T* w_;
  int nx_max_;
  int nu_max_;
};

extern template class Discretizer<float>;
extern template class Discretizer<double>;

}  // namespace hqpctl::mpc
