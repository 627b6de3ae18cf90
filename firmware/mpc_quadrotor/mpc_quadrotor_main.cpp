// Firmware image: the embedded-MPC benchmark of tests/data/mpc_quadrotor on the target. The
// linearized quadrotor (12 states, 4 inputs, input box) with NH knot points, condensed in the
// factored form (core/mpc), the 100 measured states of the benchmark's closed loop in order,
// each step warm-started from the previous one (step 0 cold). Per step: the instructions of
// the whole MPC step (bounds for the measured state, the QP, u_0) and of its QP call alone
// (SysTick under -icount shift=0), the QP's active-set steps, and |u_0 - u0_exact|.
//
// Exit code: 0 every step optimal, accurate and within budget; 16 + mpc::Status of the first
// step that is not optimal; 40 accuracy above kAccuracy; 41 stack high-water mark above its
// budget; 42 median warm step above DAQP's; 43 the build failed; 44 the cold step or the worst
// warm step above its regression guard.
#include <cstddef>
#include <cstdint>

#include "core/mpc/linear_mpc.h"
#include "firmware/mpc_quadrotor/quadrotor_data.h"
#include "firmware/target/console.h"
#include "firmware/target/instruction_counter.h"
#include "firmware/target/stack_usage.h"

namespace {

namespace q = hqpctl::firmware::quadrotor;
namespace mpc = hqpctl::mpc;
using hqpctl::firmware::Console;
using hqpctl::firmware::InstructionCounter;
using q::Scalar;

constexpr int kNx = 12;
constexpr int kNu = 4;
constexpr int kHorizon = q::kKnotPoints - 1;  // inputs u_0 .. u_{NH-2}
constexpr bool kIsDouble = sizeof(Scalar) == sizeof(double);
using Size = mpc::MpcSize<kNx, kNu, kNx, kHorizon>;

// Accuracy of u_0 against u0_exact (max over steps and inputs): the issue's double bound and
// its float target.
constexpr double kAccuracy = kIsDouble ? 1e-9 : 1e-4;

// The issue's bounds, from DAQP's figures on the same emulated core (tests/data/mpc_quadrotor/
// README.md): median instructions per warm step at NH = 10 / 20 / 30 (double / float rows),
// enforced; the cold step 0 at NH = 10 within 480,000 and the worst warm step at most half of
// DAQP's, reported (met or not). Deterministic counts, so a fixed bound is a fair test.
constexpr std::uint64_t kMedianBudget = q::kKnotPoints == 10   ? (kIsDouble ? 22720 : 22600)
                                        : q::kKnotPoints == 20 ? (kIsDouble ? 80760 : 80480)
                                                               : (kIsDouble ? 174000 : 173600);
constexpr std::uint64_t kIssueColdBound = 480000;  // NH = 10
constexpr std::uint64_t kDaqpWorstWarm = q::kKnotPoints == 10 ? 75600 : q::kKnotPoints == 20 ? 418000 : 1380000;
// Regression guards (this code's counts plus ~15%; see README.md for the measured values):
// the cold step 0 and the worst warm step.
constexpr std::uint64_t kColdGuard = q::kKnotPoints == 10 ? 660000 : q::kKnotPoints == 20 ? 4250000 : 12600000;
constexpr std::uint64_t kWorstWarmGuard = q::kKnotPoints == 10 ? 201000 : q::kKnotPoints == 20 ? 1325000 : 3000000;
constexpr std::size_t kStackBudget = 4 * 1024;

mpc::LinearMpc<Scalar, Size> g_mpc;  // static: ~2 n^2 + 2 m n scalars

double absd(double v) { return v < 0 ? -v : v; }

// Insertion sort of n counts (n <= 100): median and maximum without a library.
void sort_counts(std::uint64_t* v, int n) {
  for (int i = 1; i < n; ++i) {
    const std::uint64_t x = v[i];
    int j = i - 1;
    while (j >= 0 && v[j] > x) {
      v[j + 1] = v[j];
      --j;
    }
    v[j + 1] = x;
  }
}

void set_up_model() {
  g_mpc.resize(kNx, kNu, kNx, kHorizon);
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNx; ++j) {
      g_mpc.A(i, j) = q::kA[i * kNx + j];
      g_mpc.Q(i, j) = q::kQ[i * kNx + j];
      g_mpc.Pf(i, j) = q::kPf[i * kNx + j];
    }
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNu; ++j) g_mpc.B(i, j) = q::kB[i * kNu + j];
  for (int i = 0; i < kNu; ++i) {
    for (int j = 0; j < kNu; ++j) g_mpc.R(i, j) = q::kR[i * kNu + j];
    g_mpc.u_lo(i) = q::kUmin;
    g_mpc.u_hi(i) = q::kUmax;
  }
  g_mpc.options().clock = &InstructionCounter::now;
}

struct Record {
  std::uint64_t step[q::kSteps];
  std::uint64_t qp_step[q::kSteps];  ///< whole-step counts of the warm steps that called the QP
  std::uint64_t qp[q::kSteps];
  std::uint64_t iterations[q::kSteps];
};
Record g_rec;

}  // namespace

int main() {
  Console out;
  out.text("fw_mpc_quadrotor: ")
      .text(kIsDouble ? "double" : "float")
      .text(", NH=")
      .integer(q::kKnotPoints)
      .text(" (")
      .integer(kHorizon * kNu)
      .text(" variables, ")
      .integer(kHorizon * kNu)
      .text(" rows), factored condensed form")
      .newline();
  set_up_model();
  const std::uint64_t b0 = InstructionCounter::now();
  const mpc::Status built = g_mpc.build();
  const std::uint64_t build_instr = InstructionCounter::now() - b0 - InstructionCounter::overhead();
  out.text("build: ").text(mpc::to_string(built)).text(", instructions ").unsigned_integer(build_instr).newline();
  if (built != mpc::Status::kOptimal) return 43;

  int exit_code = 0;
  int qp_steps = 0;
  int optimal = 0;
  int shortcuts = 0;
  double worst_error = 0;
  for (int s = 0; s < q::kSteps; ++s) {
    Scalar x0[kNx];
    for (int i = 0; i < kNx; ++i) x0[i] = q::kMeasuredStates[s * kNx + i];
    const std::uint64_t t0 = InstructionCounter::now();
    const mpc::Status st = g_mpc.solve(x0);
    const std::uint64_t t1 = InstructionCounter::now();
    g_rec.step[s] = t1 - t0 - InstructionCounter::overhead();
    g_rec.qp[s] = g_mpc.qp_ticks() ? g_mpc.qp_ticks() - InstructionCounter::overhead() : 0;
    g_rec.iterations[s] = static_cast<std::uint64_t>(g_mpc.iterations());
    double err = 0;
    for (int i = 0; i < kNu; ++i) {
      const double e = absd(static_cast<double>(g_mpc.u0()[i]) - q::kU0Exact[s * kNu + i]);
      if (e > err) err = e;
    }
    if (err > worst_error) worst_error = err;
    if (st == mpc::Status::kOptimal)
      ++optimal;
    else if (exit_code == 0)
      exit_code = 16 + static_cast<int>(st);
    if (g_mpc.shortcut())
      ++shortcuts;
    else if (s > 0)
      g_rec.qp_step[qp_steps++] = g_rec.step[s];
    out.text("  step ")
        .integer(s)
        .text(": ")
        .text(mpc::to_string(st))
        .text(" it=")
        .integer(g_mpc.iterations())
        .text(g_mpc.shortcut() ? " shortcut" : "")
        .text(" instructions=")
        .unsigned_integer(g_rec.step[s])
        .text(" qp=")
        .unsigned_integer(g_rec.qp[s])
        .text(" err=")
        .scalar(err, 2)
        .newline();
  }
  // Warm steps: 1 .. 99 (step 0 is cold).
  const std::uint64_t cold = g_rec.step[0];
  const std::uint64_t cold_qp = g_rec.qp[0];
  sort_counts(g_rec.step + 1, q::kSteps - 1);
  sort_counts(g_rec.qp + 1, q::kSteps - 1);
  sort_counts(g_rec.iterations + 1, q::kSteps - 1);
  sort_counts(g_rec.qp_step, qp_steps);
  const int mid = 1 + (q::kSteps - 1) / 2;
  const std::uint64_t median = g_rec.step[mid];
  const std::uint64_t worst = g_rec.step[q::kSteps - 1];
  const std::size_t stack = hqpctl::firmware::stack_high_water();
  out.text("quadrotor NH=")
      .integer(q::kKnotPoints)
      .text(": ")
      .integer(optimal)
      .text(" of ")
      .integer(q::kSteps)
      .text(" steps optimal, ")
      .integer(shortcuts)
      .text(" by the unconstrained shortcut")
      .newline();
  out.text("  instructions per step: cold step 0 ")
      .unsigned_integer(cold)
      .text(" (qp ")
      .unsigned_integer(cold_qp)
      .text("), warm median ")
      .unsigned_integer(median)
      .text(" (qp ")
      .unsigned_integer(g_rec.qp[mid])
      .text("), warm max ")
      .unsigned_integer(worst)
      .text(" (qp ")
      .unsigned_integer(g_rec.qp[q::kSteps - 1])
      .text(")")
      .newline();
  out.text("  warm steps that called the QP: ")
      .integer(qp_steps)
      .text(", their median ")
      .unsigned_integer(qp_steps > 0 ? g_rec.qp_step[qp_steps / 2] : 0)
      .newline();
  out.text("  QP iterations warm median ")
      .unsigned_integer(g_rec.iterations[mid])
      .text(" max ")
      .unsigned_integer(g_rec.iterations[q::kSteps - 1])
      .newline();
  out.text("  DAQP: median ")
      .unsigned_integer(kMedianBudget)
      .text(median <= kMedianBudget ? " (met)" : " (NOT met)")
      .text(", worst warm ")
      .unsigned_integer(kDaqpWorstWarm)
      .text(" (target half, ")
      .unsigned_integer(kDaqpWorstWarm / 2)
      .text(worst <= kDaqpWorstWarm / 2 ? ": met)" : ": not met)");
  if (q::kKnotPoints == 10)
    out.text("; cold step 0 bound ")
        .unsigned_integer(kIssueColdBound)
        .text(cold <= kIssueColdBound ? " (met)" : " (not met)");
  out.newline();
  out.text("  accuracy max |u0 - u0_exact| ")
      .scalar(worst_error, 3)
      .text(" (bound ")
      .scalar(kAccuracy, 1)
      .text(")")
      .newline();
  out.text("  RAM: MPC object ")
      .unsigned_integer(sizeof(g_mpc))
      .text(" bytes; stack used ")
      .unsigned_integer(stack)
      .text(" bytes; build ")
      .unsigned_integer(build_instr)
      .text(" instructions")
      .newline();
  if (exit_code == 0 && worst_error > kAccuracy) exit_code = 40;
  if (exit_code == 0 && stack > kStackBudget) exit_code = 41;
  if (exit_code == 0 && median > kMedianBudget) exit_code = 42;
  if (exit_code == 0 && (cold > kColdGuard || worst > kWorstWarmGuard)) exit_code = 44;
  out.text("exit code ").integer(exit_code).newline();
  return exit_code;
}
