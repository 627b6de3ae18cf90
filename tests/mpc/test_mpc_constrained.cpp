// Constrained LTI MPC: the condensed QP (factored and input forms) against the same MPC in
// multiple-shooting form (states as variables, dynamics as equality rows; tests/mpc/
// mpc_test_util.h) solved by core/qp: same status, same optimal inputs and cost, on random
// problems with input, rate and state bounds (soft and hard), outputs, M < P and references.
#include <cstdio>
#include <memory>
#include <random>

#include "core/mpc/linear_mpc.h"
#include "mpc_test_util.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
using test::MatD;
using test::VecD;
using Size = mpc::MpcSize<5, 2, 5, 8, 5, 2>;
std::unique_ptr<mpc::LinearMpc<double, Size>> g_mpc = std::make_unique<mpc::LinearMpc<double, Size>>();
test::MsReference g_ref;

struct Tally {
  int optimal = 0, infeasible = 0, active = 0, cases = 0;
  double worst_u = 0, worst_cost = 0;
};

void compare(const test::LtiData& d, bool soft, std::mt19937& g, Tally& tally) {
  std::normal_distribution<double> N(0, 1);
  VecD x0(d.nx), up(d.nu);
  for (int i = 0; i < d.nx; ++i) x0(i) = 1.5 * N(g);
  for (int i = 0; i < d.nu; ++i) up(i) = 0.2 * N(g);
  const double sw = 50.0, sl = 5.0;
  const test::MsReference::Result ref = g_ref.solve(d, x0, up, soft, sw, sl);
  for (mpc::Form form : {mpc::Form::kFactored, mpc::Form::kInputs}) {
    CHECK_TRUE(test::load(d, *g_mpc));
    g_mpc->options().form = form;
    g_mpc->options().soft_state_constraints = soft;
    g_mpc->options().slack_weight = sw;
    g_mpc->options().slack_linear_weight = sl;
    LONGS_EQUAL(0, static_cast<int>(g_mpc->build()));
    double x[5], u_prev[2];
    for (int i = 0; i < d.nx; ++i) x[i] = x0(i);
    for (int i = 0; i < d.nu; ++i) u_prev[i] = up(i);
    const mpc::Status st = g_mpc->solve(x, u_prev);
    ++tally.cases;
    if (ref.status == qp::Status::kInfeasible) {
      LONGS_EQUAL(static_cast<int>(mpc::Status::kInfeasible), static_cast<int>(st));
      ++tally.infeasible;
      continue;
    }
    LONGS_EQUAL(static_cast<int>(qp::Status::kOptimal), static_cast<int>(ref.status));
    LONGS_EQUAL(0, static_cast<int>(st));
    ++tally.optimal;
    if (!g_mpc->shortcut() && g_mpc->iterations() > 0) ++tally.active;
    double u[8 * 2];
    const double cost = g_mpc->predict(nullptr, 0, u, 2);
    const double scale = 1.0 + ref.u.cwiseAbs().maxCoeff();
    double err = 0;
    for (int k = 0; k < d.P; ++k)
      for (int i = 0; i < d.nu; ++i) err = std::max(err, std::fabs(u[k * 2 + i] - ref.u(i, k)));
    tally.worst_u = std::max(tally.worst_u, err / scale);
    tally.worst_cost = std::max(tally.worst_cost, std::fabs(cost - ref.cost) / (1.0 + std::fabs(ref.cost)));
  }
}

}  // namespace

TEST_GROUP(MpcConstrained){};

TEST(MpcConstrained, CondensedFormsEqualMultipleShooting) {
  std::mt19937 g(21);
  std::uniform_int_distribution<int> dx(1, 5), du(1, 2), dp(1, 8);
  std::uniform_real_distribution<double> U(0, 1);
  Tally soft, hard;
  for (int t = 0; t < 400; ++t) {
    test::RandomLtiOptions o;
    o.nx = dx(g);
    o.nu = du(g);
    o.P = dp(g);
    o.M = U(g) < 0.3 ? 1 + static_cast<int>(U(g) * o.P) : 0;
    o.outputs = U(g) < 0.3;
    o.ny = 1 + static_cast<int>(U(g) * 4);
    o.rate_weight = U(g) < 0.4;
    o.affine = U(g) < 0.3;
    o.references = U(g) < 0.4;
    o.input_bounds = U(g) < 0.9;
    o.state_bounds = U(g) < 0.6;
    o.rate_bounds = U(g) < 0.3;
    const test::LtiData d = test::random_lti(g, o);
    compare(d, true, g, soft);
    compare(d, false, g, hard);
  }
  std::printf("\n  soft: %d optimal (%d with active bounds), worst input error %.2e, cost %.2e\n", soft.optimal,
              soft.active, soft.worst_u, soft.worst_cost);
  std::printf("  hard: %d optimal (%d with active bounds), %d infeasible, worst input error %.2e, cost %.2e\n",
              hard.optimal, hard.active, hard.infeasible, hard.worst_u, hard.worst_cost);
  CHECK_TRUE(soft.worst_u <= 1e-7 && hard.worst_u <= 1e-7);
  CHECK_TRUE(soft.worst_cost <= 1e-8 && hard.worst_cost <= 1e-8);
  LONGS_EQUAL(0, soft.infeasible);  // soft state bounds: never infeasible
  CHECK_TRUE(soft.active > 200 && hard.active > 100 && hard.infeasible > 20);
}
