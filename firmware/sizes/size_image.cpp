// Flash-per-instantiation probe: the same program with qp::Solver<Scalar, N, M> at one or
// two capacities (SIZE_A_N/M, optional SIZE_B_N/M), or none (SIZE_BASELINE). Each solver
// solves the hand-computed problem, so its code is really linked and checked (exit 0 only
// if every solve is optimal with the hand optimum). The text sizes of these images, side
// by side, show what one more capacity costs (sizes_report.cmake).
#include "firmware/smoke/hand_problem.h"
#include "firmware/target/console.h"

#ifndef SIZE_BASELINE
#include "core/qp/qp_solver.h"
#endif

namespace {

using hqpctl::firmware::smoke::Scalar;
namespace smoke = hqpctl::firmware::smoke;

#ifndef SIZE_BASELINE
double absd(double v) { return v < 0 ? -v : v; }

template <int N, int M>
int solve_hand() {
  static hqpctl::qp::Solver<Scalar, N, M> solver;
  const hqpctl::qp::Status status = solver.solve(smoke::kHand.view());
  bool x_ok = true;
  for (int i = 0; i < 3; ++i) {
    x_ok = x_ok && absd(static_cast<double>(solver.x()[i]) - smoke::kHandX[i]) <= 1e-4;
  }
  hqpctl::firmware::Console out;
  out.text("capacity ")
      .integer(N)
      .text(" x ")
      .integer(M)
      .text(": ")
      .text(hqpctl::qp::to_string(status))
      .text(", x = (");
  for (int i = 0; i < 3; ++i) out.text(i ? ", " : "").scalar(solver.x()[i], 8);
  out.text(x_ok ? ") = hand optimum" : ") != hand optimum (0.25, 1.25, 1.5)").newline();
  if (status != hqpctl::qp::Status::kOptimal) return 16 + static_cast<int>(status);
  return x_ok ? 0 : 40;
}
#endif

}  // namespace

int main() {
  int code = 0;
#ifdef SIZE_BASELINE
  // Same console use as the solver images, no solver.
  hqpctl::firmware::Console out;
  out.text("baseline: ").integer(smoke::kHand.n).newline();
#else
  code = solve_hand<SIZE_A_N, SIZE_A_M>();
#ifdef SIZE_B_N
  if (code == 0) code = solve_hand<SIZE_B_N, SIZE_B_M>();
#endif
#endif
  return code;
}
