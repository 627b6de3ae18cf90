// Linear time-varying MPC: A_k, B_k, c_k and input bounds per stage, H, F, G, W, S rebuilt every
// period. Against the multiple-shooting QP with the same per-stage data (an independent
// formulation), both condensed forms; and a receding-horizon run in which each rebuild is
// warm-started from the previous active set shifted by one stage, which must give the answers
// of the unshifted warm start.
#include <cmath>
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
using Size = mpc::MpcSize<4, 2, 4, 8, 4, 2, true>;
using Mpc = mpc::LinearMpc<double, Size>;
std::unique_ptr<Mpc> g_mpc = std::make_unique<Mpc>();
std::unique_ptr<Mpc> g_mpc2 = std::make_unique<Mpc>();
test::MsReference g_ref;
}  // namespace

TEST_GROUP(MpcLtv){};

TEST(MpcLtv, CondensedFormsEqualMultipleShooting) {
  std::mt19937 g(41);
  std::uniform_int_distribution<int> dx(1, 4), du(1, 2), dp(1, 8);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N(0, 1);
  int optimal = 0, infeasible = 0, active = 0;
  double worst = 0;
  for (int t = 0; t < 300; ++t) {
    test::RandomLtiOptions o;
    o.nx = dx(g);
    o.nu = du(g);
    o.P = dp(g);
    o.M = U(g) < 0.3 ? 1 + static_cast<int>(U(g) * o.P) : 0;
    o.rate_weight = U(g) < 0.4;
    o.references = U(g) < 0.4;
    o.input_bounds = true;
    o.state_bounds = U(g) < 0.5;
    o.rate_bounds = U(g) < 0.3;
    test::LtiData d = test::random_lti(g, o);
    test::make_time_varying(g, d, 0.2);
    const bool soft = U(g) < 0.5;
    VecD x0(d.nx), up(d.nu);
    for (int i = 0; i < d.nx; ++i) x0(i) = 1.5 * N(g);
    for (int i = 0; i < d.nu; ++i) up(i) = 0.2 * N(g);
    const test::MsReference::Result ref = g_ref.solve(d, x0, up, soft, 50.0, 5.0);
    for (mpc::Form form : {mpc::Form::kFactored, mpc::Form::kInputs}) {
      CHECK_TRUE(test::load(d, *g_mpc));
      g_mpc->options().form = form;
      g_mpc->options().soft_state_constraints = soft;
      g_mpc->options().slack_weight = 50.0;
      g_mpc->options().slack_linear_weight = 5.0;
      LONGS_EQUAL(0, static_cast<int>(g_mpc->build()));
      double x[4], u_prev[2];
      for (int i = 0; i < d.nx; ++i) x[i] = x0(i);
      for (int i = 0; i < d.nu; ++i) u_prev[i] = up(i);
      const mpc::Status st = g_mpc->solve(x, u_prev);
      if (ref.status == qp::Status::kInfeasible) {
        LONGS_EQUAL(static_cast<int>(mpc::Status::kInfeasible), static_cast<int>(st));
        ++infeasible;
        continue;
      }
      LONGS_EQUAL(0, static_cast<int>(ref.status));
      LONGS_EQUAL(0, static_cast<int>(st));
      ++optimal;
      active += g_mpc->iterations() > 0;
      double u[16];
      const double cost = g_mpc->predict(nullptr, 0, u, 2);
      for (int k = 0; k < d.P; ++k)
        for (int i = 0; i < d.nu; ++i)
          worst = std::max(worst, std::fabs(u[k * 2 + i] - ref.u(i, k)) / (1 + ref.u.cwiseAbs().maxCoeff()));
      DOUBLES_EQUAL(ref.cost, cost, 1e-8 * (1 + std::fabs(ref.cost)));
    }
  }
  std::printf("\n  LTV: %d optimal (%d with active bounds), %d infeasible, worst input error %.2e\n", optimal, active,
              infeasible, worst);
  CHECK_TRUE(worst <= 1e-7);
  CHECK_TRUE(active > 150 && infeasible > 5);
}

// A receding horizon over a time-varying system: at period t the model is the stage data of
// periods t .. t+P-1 (so consecutive problems overlap in all but one stage). Rebuilt every
// period; with and without the shifted working set, the same inputs.
TEST(MpcLtv, ShiftedWorkingSetGivesTheSameAnswers) {
  std::mt19937 g(42);
  std::normal_distribution<double> N(0, 1);
  long steps_shift = 0, steps_plain = 0;
  double worst = 0;
  for (int run = 0; run < 20; ++run) {
    test::RandomLtiOptions o;
    o.nx = 4;
    o.nu = 2;
    o.P = 8;
    o.input_bounds = true;
    o.state_bounds = true;
    test::LtiData base = test::random_lti(g, o);
    test::LtiData longer = base;
    longer.P = 8 + 40;
    test::make_time_varying(g, longer, 0.1);
    VecD x(4);
    for (int i = 0; i < 4; ++i) x(i) = 1.5 * N(g);
    for (int t = 0; t < 40; ++t) {
      test::LtiData d = base;
      d.As.assign(longer.As.begin() + t, longer.As.begin() + t + 8);
      d.Bs.assign(longer.Bs.begin() + t, longer.Bs.begin() + t + 8);
      d.cs.assign(longer.cs.begin() + t, longer.cs.begin() + t + 8);
      d.u_los.assign(longer.u_los.begin() + t, longer.u_los.begin() + t + 8);
      d.u_his.assign(longer.u_his.begin() + t, longer.u_his.begin() + t + 8);
      d.has_c = true;
      double xa[4];
      for (int i = 0; i < 4; ++i) xa[i] = x(i);
      CHECK_TRUE(test::load(d, *g_mpc));
      CHECK_TRUE(test::load(d, *g_mpc2));
      g_mpc->options().shift_working_set = true;
      g_mpc2->options().shift_working_set = false;
      LONGS_EQUAL(0, static_cast<int>(g_mpc->build()));
      LONGS_EQUAL(0, static_cast<int>(g_mpc2->build()));
      LONGS_EQUAL(0, static_cast<int>(g_mpc->solve(xa)));
      LONGS_EQUAL(0, static_cast<int>(g_mpc2->solve(xa)));
      steps_shift += g_mpc->iterations();
      steps_plain += g_mpc2->iterations();
      VecD u(2);
      for (int i = 0; i < 2; ++i) {
        worst = std::max(worst, std::fabs(g_mpc->u0()[i] - g_mpc2->u0()[i]));
        u(i) = g_mpc->u0()[i];
      }
      x = d.As[0] * x + d.Bs[0] * u + d.cs[0];
    }
  }
  std::printf(
      "\n  receding LTV: active-set steps %ld with the shifted working set, %ld without; "
      "max |du0| %.1e\n",
      steps_shift, steps_plain, worst);
  CHECK_TRUE(worst <= 1e-9);
  CHECK_TRUE(steps_shift < steps_plain);
}
