// Firmware smoke image: solves fixed QPs with the same core/qp code as the host, prints the
// results and the instructions each solve took (SysTick under -icount shift=0), checks them
// against independent references and exits with the verdict:
//   0            every problem optimal and correct
//   16 + status  the first problem whose status was not optimal (qp::Status value)
//   40           optimal but wrong: objective, x/y of the hand problem, or the KKT check
//                below (computed here from the problem data, not taken from the solver)
//   41           all correct, but the stack high-water mark exceeded kStackBudget
// References: the hand-computed optimum (hand_problem.h) and the published Maros-Meszaros
// objectives (embedded from tests/data by embed_problems.cmake).
#include <cstddef>
#include <cstdint>

#include "core/qp/qp_solver.h"
#include "firmware/smoke/hand_problem.h"
#include "firmware/smoke/maros_meszaros_problems.h"
#include "firmware/target/console.h"
#include "firmware/target/instruction_counter.h"
#include "firmware/target/stack_usage.h"

namespace {

using hqpctl::firmware::Console;
using hqpctl::firmware::InstructionCounter;
using hqpctl::firmware::smoke::EmbeddedProblem;
using hqpctl::firmware::smoke::Scalar;
namespace qp = hqpctl::qp;

// Capacity of the one solver instance: the largest embedded problem (QAFIRO: 32 x 59).
constexpr int kMaxVariables = 32;
constexpr int kMaxRows = 64;

// Acceptance, per scalar. double: the Maros-Meszaros criterion of tests/qp (objective within
// 1e-6 relative, absolute below 1). float (24-bit mantissa, eps 1.2e-7): the solver's own
// tolerances are floored near 1e-5, and the objective adds up terms as large as the
// constant r (HS268: r = 14463 against an optimum of 5.7e-7), so it is checked relative to
// max(1, |reference|, |r|) at 1e-4.
constexpr bool kIsDouble = sizeof(Scalar) == sizeof(double);
constexpr double kObjectiveTol = kIsDouble ? 1e-6 : 1e-4;
constexpr double kHandTol = kIsDouble ? 1e-9 : 1e-4;  // x, y of the hand problem (absolute)
// Scaled KKT residuals (kkt_check): the solver stops at 1e-9 in its own scaling (double);
// float rounding of n-term sums is ~1e-5. Measured worst: 3e-14 (double), 2e-5 (float).
constexpr double kKktTol = kIsDouble ? 1e-8 : 1e-4;

// Stack budget for solving (the solver's workspace is in the solver object, so a solve
// needs only a small frame: 1.1 KiB measured, the whole image included). A solver that
// starts putting n x n temporaries on the stack would cross it: 32 x 32 doubles are 8 KiB.
constexpr std::size_t kStackBudget = 4 * 1024;

// Static: a solver instance is ~2 NMax^2 scalars, too big for a habit of stack locals.
qp::Solver<Scalar, kMaxVariables, kMaxRows> g_solver;

double absd(double v) { return v < 0 ? -v : v; }
double maxd(double a, double b) { return a > b ? a : b; }

// KKT residuals of (x, y) computed here, in double, from the problem data:
//   stationarity |P x + q + A'y|_inf / max(1, |q|, |Px|, |A'y|)
//   primal       max_i violation of l_i <= a_i x <= u_i / max(1, |bound|)
//   dual sign    y_i > 0 needs a finite u_i and a_i x at it; y_i < 0 likewise for l_i
// Returns the largest, so one number says "KKT holds to this relative accuracy".
double kkt_check(const EmbeddedProblem& p, const Scalar* x, const Scalar* y) {
  double worst = 0;
  double stat_scale = 1;
  double stat = 0;
  for (int i = 0; i < p.n; ++i) {
    double px = 0;
    for (int j = 0; j < p.n; ++j) px += static_cast<double>(p.P[i * p.n + j]) * static_cast<double>(x[j]);
    double aty = 0;
    for (int r = 0; r < p.m; ++r) aty += static_cast<double>(p.A[r * p.n + i]) * static_cast<double>(y[r]);
    const double qi = static_cast<double>(p.q[i]);
    stat = maxd(stat, absd(px + qi + aty));
    stat_scale = maxd(stat_scale, maxd(absd(qi), maxd(absd(px), absd(aty))));
  }
  worst = maxd(worst, stat / stat_scale);
  for (int r = 0; r < p.m; ++r) {
    double ax = 0;
    for (int j = 0; j < p.n; ++j) ax += static_cast<double>(p.A[r * p.n + j]) * static_cast<double>(x[j]);
    const double l = static_cast<double>(p.l[r]);
    const double u = static_cast<double>(p.u[r]);
    const bool l_finite = l > -qp::kInfinity;
    const bool u_finite = u < qp::kInfinity;
    if (l_finite) worst = maxd(worst, (l - ax) / maxd(1, absd(l)));
    if (u_finite) worst = maxd(worst, (ax - u) / maxd(1, absd(u)));
    const double yr = static_cast<double>(y[r]);
    // Complementarity: |y| times the distance to the bound it pushes against.
    if (yr > 0) worst = maxd(worst, u_finite ? yr * absd(u - ax) / maxd(1, absd(u)) / stat_scale : yr);
    if (yr < 0) worst = maxd(worst, l_finite ? -yr * absd(ax - l) / maxd(1, absd(l)) / stat_scale : -yr);
  }
  return worst;
}

struct Outcome {
  int exit_code = 0;
  std::uint64_t instructions = 0;
};

Outcome solve_and_check(Console& out, const EmbeddedProblem& p, const double* x_ref, const double* y_ref) {
  Outcome o;
  const qp::ProblemView<Scalar> view = p.view();
  g_solver.reset();
  const std::uint64_t t0 = InstructionCounter::now();
  const qp::Status status = g_solver.solve(view);
  const std::uint64_t t1 = InstructionCounter::now();
  o.instructions = t1 - t0 - InstructionCounter::overhead();
  const qp::ResultView<Scalar> res = g_solver.result();
  const int cold_iterations = res.iterations;

  // Warm re-solve of the identical problem (the control-loop case: nothing moved).
  const std::uint64_t t2 = InstructionCounter::now();
  const qp::Status warm_status = g_solver.solve(view, qp::Matrices::kUnchanged);
  const std::uint64_t t3 = InstructionCounter::now();
  const std::uint64_t warm_instructions = t3 - t2 - InstructionCounter::overhead();
  const qp::ResultView<Scalar> warm = g_solver.result();

  const double objective = static_cast<double>(res.objective) + p.r;
  const double error = absd(objective - p.reference_objective);
  const double scale =
      kIsDouble ? maxd(1, absd(p.reference_objective)) : maxd(1, maxd(absd(p.reference_objective), absd(p.r)));
  const bool objective_ok = error <= kObjectiveTol * scale;
  const double kkt = kkt_check(p, warm.x, warm.y);
  bool ok = status == qp::Status::kOptimal && warm_status == qp::Status::kOptimal && objective_ok && kkt <= kKktTol;
  bool hand_ok = true;
  if (x_ref != nullptr) {
    for (int i = 0; i < p.n; ++i) hand_ok = hand_ok && absd(static_cast<double>(res.x[i]) - x_ref[i]) <= kHandTol;
    for (int i = 0; i < p.m; ++i) hand_ok = hand_ok && absd(static_cast<double>(res.y[i]) - y_ref[i]) <= kHandTol;
  }

  out.text(p.name)
      .text(": n=")
      .integer(p.n)
      .text(" m=")
      .integer(p.m)
      .text(" status=")
      .text(qp::to_string(status))
      .text(" iterations=")
      .integer(cold_iterations)
      .text(" objective=")
      .scalar(objective, 10)
      .text(" reference=")
      .scalar(p.reference_objective, 10)
      .text(" error=")
      .scalar(error, 2)
      .newline();
  out.text("    instructions cold=")
      .unsigned_integer(o.instructions)
      .text(" warm=")
      .unsigned_integer(warm_instructions)
      .text(" (warm ")
      .text(qp::to_string(warm_status))
      .text(", ")
      .integer(warm.iterations)
      .text(" iterations)")
      .text(" kkt=")
      .scalar(kkt, 2);
  if (x_ref != nullptr) {
    out.text(" x=(");
    for (int i = 0; i < p.n; ++i) out.text(i ? ", " : "").scalar(res.x[i], 8);
    out.text(") y=(");
    for (int i = 0; i < p.m; ++i) out.text(i ? ", " : "").scalar(res.y[i], 8);
    out.text(hand_ok ? ") = hand optimum" : ") != hand optimum");
  }
  out.text(ok && hand_ok ? "  ok" : "  WRONG").newline();

  if (status != qp::Status::kOptimal) {
    o.exit_code = 16 + static_cast<int>(status);
  } else if (warm_status != qp::Status::kOptimal) {
    o.exit_code = 16 + static_cast<int>(warm_status);
  } else if (!ok || !hand_ok) {
    o.exit_code = 40;
  }
  return o;
}

}  // namespace

int main() {
  Console out;
  out.text("hqpctl firmware smoke: ")
      .text(kIsDouble ? "double" : "float")
      .text(", solver capacity ")
      .integer(kMaxVariables)
      .text(" x ")
      .integer(kMaxRows)
      .newline();
  int exit_code = 0;
  std::uint64_t total = 0;
  Outcome hand = solve_and_check(out, hqpctl::firmware::smoke::kHand, hqpctl::firmware::smoke::kHandX,
                                 hqpctl::firmware::smoke::kHandY);
  exit_code = hand.exit_code;
  total += hand.instructions;
  int solved = 0;
  int count = 0;
  for (const EmbeddedProblem& p : hqpctl::firmware::smoke::kMarosMeszaros) {
    const Outcome o = solve_and_check(out, p, nullptr, nullptr);
    ++count;
    if (o.exit_code == 0) ++solved;
    if (exit_code == 0) exit_code = o.exit_code;
    total += o.instructions;
  }
  const std::size_t stack = hqpctl::firmware::stack_high_water();
  out.text("Maros-Meszaros: ")
      .integer(solved)
      .text(" of ")
      .integer(count)
      .text(" correct; cold instructions total ")
      .unsigned_integer(total)
      .text("; stack used ")
      .unsigned_integer(stack)
      .text(" of ")
      .unsigned_integer(hqpctl::firmware::stack_size())
      .text(" bytes (budget ")
      .unsigned_integer(kStackBudget)
      .text(")")
      .newline();
  if (exit_code == 0 && stack > kStackBudget) exit_code = 41;
  out.text("exit code ").integer(exit_code).newline();
  return exit_code;
}
