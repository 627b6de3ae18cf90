// A QP stored as constant tables in the image (flash on hardware), in the solver's form
// minimize 1/2 x'Px + q'x + r  subject to  l <= Ax <= u, plus its published optimum.
#pragma once

#include "core/qp/problem.h"

namespace hqpctl::firmware::smoke {

// The image's scalar: double on the Cortex-M7 build, float on the Cortex-M4F build.
using Scalar = HQPCTL_SCALAR;

template <typename V>
constexpr Scalar S(V v) {
  return static_cast<Scalar>(v);
}

struct EmbeddedProblem {
  const char* name;
  int n;
  int m;
  const Scalar* P;  // n x n row-major
  const Scalar* q;
  const Scalar* A;  // m x n row-major
  const Scalar* l;
  const Scalar* u;
  double r;                    // constant term of the objective (not seen by the solver)
  double reference_objective;  // published optimum, including r

  qp::ProblemView<Scalar> view() const {
    qp::ProblemView<Scalar> v;
    v.n = n;
    v.m = m;
    v.P = P;
    v.ldp = n;
    v.q = q;
    v.A = A;
    v.lda = n;
    v.l = l;
    v.u = u;
    return v;
  }
};

}  // namespace hqpctl::firmware::smoke
