#pragma once
// The unicycle x' = v cos(theta), y' = v sin(theta), theta' = omega as an mpc::NonlinearModel,
// with analytic Jacobians (or without: the linearization then differentiates numerically).
#include <cmath>

#include "core/mpc/nonlinear_model.h"

namespace hqpctl::test {

template <typename T>
struct Unicycle final : mpc::NonlinearModel<T> {
  bool analytic = true;
  int num_states() const override { return 3; }
  int num_inputs() const override { return 2; }
  void f(const T* x, const T* u, T* xd) const override {
    xd[0] = u[0] * std::cos(x[2]);
    xd[1] = u[0] * std::sin(x[2]);
    xd[2] = u[1];
  }
  bool jacobians(const T* x, const T* u, T* fx, int ldx, T* fu, int ldu) const override {
    if (!analytic) return false;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) fx[i * ldx + j] = T(0);
      for (int j = 0; j < 2; ++j) fu[i * ldu + j] = T(0);
    }
    fx[0 * ldx + 2] = -u[0] * std::sin(x[2]);
    fx[1 * ldx + 2] = u[0] * std::cos(x[2]);
    fu[0 * ldu + 0] = std::cos(x[2]);
    fu[1 * ldu + 0] = std::sin(x[2]);
    fu[2 * ldu + 1] = T(1);
    return true;
  }
};

}  // namespace hqpctl::test
