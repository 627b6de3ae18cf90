// Firmware image: the embedded-MPC benchmark (tests/data/mpc_quadrotor) by the multiple-shooting
// path with linear memory: core/mpc's Riccati interior-point method (RiccatiMpc), every step
// solved from its own start (no warm start). Per step: instructions (SysTick under -icount
// shift=0), interior-point iterations, |u_0 - u0_exact|; and the RAM of the solver object.
//
// Exit code: 0 every step optimal, accurate, and within the guards; 16 + mpc::Status of the
// first step that is not optimal; 40 accuracy above kAccuracy; 41 stack above its budget; 42
// the object above 48 KB at NH = 30 in double (the RAM target); 44 the worst step above
// its regression guard.
#include <cstddef>
#include <cstdint>

#include "core/mpc/riccati_mpc.h"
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
constexpr int kHorizon = q::kKnotPoints - 1;
constexpr bool kIsDouble = sizeof(Scalar) == sizeof(double);
// double: the bound; float: this method's float convergence is limited to 1e-3
// relative (README.md), measured 2.99e-4 / 3.9e-4 / 1.6e-3 on the host.
constexpr double kAccuracy = kIsDouble ? 1e-9 : 5e-3;
constexpr std::size_t kRamTarget = 48 * 1024;
// This code's worst step plus ~15% (README.md has the measured values).
constexpr std::uint64_t kWorstGuard = q::kKnotPoints == 10 ? 12200000 : q::kKnotPoints == 20 ? 27600000 : 42300000;
constexpr std::size_t kStackBudget = 4 * 1024;

mpc::RiccatiMpc<Scalar, kNx, kNu, kHorizon> g_ipm;

double absd(double v) { return v < 0 ? -v : v; }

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

std::uint64_t g_steps[q::kSteps];
std::uint64_t g_iters[q::kSteps];

}  // namespace

int main() {
  Console out;
  out.text("fw_mpc_quadrotor_ipm: ")
      .text(kIsDouble ? "double" : "float")
      .text(", NH=")
      .integer(q::kKnotPoints)
      .text(", Riccati interior point (multiple shooting)")
      .newline();
  g_ipm.resize(kNx, kNu, kHorizon);
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNx; ++j) {
      g_ipm.A(i, j) = q::kA[i * kNx + j];
      g_ipm.Q(i, j) = q::kQ[i * kNx + j];
      g_ipm.Pf(i, j) = q::kPf[i * kNx + j];
    }
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNu; ++j) g_ipm.B(i, j) = q::kB[i * kNu + j];
  for (int i = 0; i < kNu; ++i) {
    for (int j = 0; j < kNu; ++j) g_ipm.R(i, j) = q::kR[i * kNu + j];
    g_ipm.u_lo(i) = q::kUmin;
    g_ipm.u_hi(i) = q::kUmax;
  }
  int exit_code = 0, optimal = 0;
  double worst_error = 0;
  for (int s = 0; s < q::kSteps; ++s) {
    Scalar x0[kNx];
    for (int i = 0; i < kNx; ++i) x0[i] = q::kMeasuredStates[s * kNx + i];
    const std::uint64_t t0 = InstructionCounter::now();
    const mpc::Status st = g_ipm.solve(x0);
    g_steps[s] = InstructionCounter::now() - t0 - InstructionCounter::overhead();
    g_iters[s] = static_cast<std::uint64_t>(g_ipm.iterations());
    double err = 0;
    for (int i = 0; i < kNu; ++i) {
      const double e = absd(static_cast<double>(g_ipm.u0()[i]) - q::kU0Exact[s * kNu + i]);
      if (e > err) err = e;
    }
    if (err > worst_error) worst_error = err;
    if (st == mpc::Status::kOptimal)
      ++optimal;
    else if (exit_code == 0)
      exit_code = 16 + static_cast<int>(st);
    out.text("  step ")
        .integer(s)
        .text(": ")
        .text(mpc::to_string(st))
        .text(" it=")
        .integer(g_ipm.iterations())
        .text(" instructions=")
        .unsigned_integer(g_steps[s])
        .text(" err=")
        .scalar(err, 2)
        .newline();
  }
  sort_counts(g_steps, q::kSteps);
  sort_counts(g_iters, q::kSteps);
  const std::uint64_t median = g_steps[q::kSteps / 2], worst = g_steps[q::kSteps - 1];
  const std::size_t stack = hqpctl::firmware::stack_high_water();
  out.text("quadrotor ipm NH=")
      .integer(q::kKnotPoints)
      .text(": ")
      .integer(optimal)
      .text(" of ")
      .integer(q::kSteps)
      .text(" steps optimal")
      .newline();
  out.text("  instructions per step: median ")
      .unsigned_integer(median)
      .text(", max ")
      .unsigned_integer(worst)
      .text("; iterations median ")
      .unsigned_integer(g_iters[q::kSteps / 2])
      .text(" max ")
      .unsigned_integer(g_iters[q::kSteps - 1])
      .newline();
  out.text("  accuracy max |u0 - u0_exact| ")
      .scalar(worst_error, 3)
      .text(" (bound ")
      .scalar(kAccuracy, 1)
      .text(")")
      .newline();
  out.text("  RAM: solver object ")
      .unsigned_integer(sizeof(g_ipm))
      .text(" bytes (target ")
      .unsigned_integer(kRamTarget)
      .text(" at NH=30, double); stack used ")
      .unsigned_integer(stack)
      .text(" bytes")
      .newline();
  if (exit_code == 0 && worst_error > kAccuracy) exit_code = 40;
  if (exit_code == 0 && stack > kStackBudget) exit_code = 41;
  if (exit_code == 0 && kIsDouble && q::kKnotPoints == 30 && sizeof(g_ipm) > kRamTarget) exit_code = 42;
  if (exit_code == 0 && worst > kWorstGuard) exit_code = 44;
  out.text("exit code ").integer(exit_code).newline();
  return exit_code;
}
