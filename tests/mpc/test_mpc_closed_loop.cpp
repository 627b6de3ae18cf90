// Constraints hold on closed-loop runs. Random systems with input, rate and soft state bounds
// run 60 steps from random initial states (plant = model, or model plus a disturbance):
//  - every step is optimal (soft state bounds: a disturbed state never makes it infeasible);
//  - the applied inputs and their rates are within their bounds (hard rows, 1e-9);
//  - whenever the problem with *hard* state bounds is feasible at a step (checked by the
//    independent multiple-shooting QP), the soft MPC's next state meets the state bounds: the
//    exact penalty spends no slack when none is needed.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "core/mpc/linear_mpc.h"
#include "mpc_test_util.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
using test::VecD;
using Size = mpc::MpcSize<4, 2, 4, 8, 4, 2>;
std::unique_ptr<mpc::LinearMpc<double, Size>> g_mpc = std::make_unique<mpc::LinearMpc<double, Size>>();
test::MsReference g_ref;
}  // namespace

TEST_GROUP(MpcClosedLoop){};

TEST(MpcClosedLoop, ConstraintsHold) {
  std::mt19937 g(31);
  std::uniform_int_distribution<int> dx(2, 4), du(1, 2), dp(3, 8);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  const double sw = 1e3, sl = 1e4;  // exact penalty: above every multiplier of these problems
  int steps = 0, feasible_steps = 0, active_steps = 0;
  double worst_u = 0, worst_rate = 0, worst_state = 0;
  for (int run = 0; run < 60; ++run) {
    test::RandomLtiOptions o;
    o.nx = dx(g);
    o.nu = du(g);
    o.P = dp(g);
    o.radius = U(g) < 0.5 ? 0.97 : 1.03;
    o.input_bounds = true;
    o.rate_bounds = U(g) < 0.5;
    o.state_bounds = true;
    o.rate_weight = U(g) < 0.5;
    test::LtiData d = test::random_lti(g, o);
    const bool disturbed = run % 2 == 1;
    CHECK_TRUE(test::load(d, *g_mpc));
    g_mpc->options().form = run % 3 == 0 ? mpc::Form::kInputs : mpc::Form::kFactored;
    g_mpc->options().slack_weight = sw;
    g_mpc->options().slack_linear_weight = sl;
    LONGS_EQUAL(0, static_cast<int>(g_mpc->build()));
    VecD x(d.nx), up = VecD::Zero(d.nu);
    for (int i = 0; i < d.nx; ++i) x(i) = 1.5 * N(g);
    for (int k = 0; k < 60; ++k) {
      double xa[4], ua[2];
      for (int i = 0; i < d.nx; ++i) xa[i] = x(i);
      for (int i = 0; i < d.nu; ++i) ua[i] = up(i);
      LONGS_EQUAL(0, static_cast<int>(g_mpc->solve(xa, ua)));
      active_steps += !g_mpc->shortcut() && g_mpc->iterations() > 0;
      VecD u(d.nu);
      for (int i = 0; i < d.nu; ++i) {
        u(i) = g_mpc->u0()[i];
        worst_u = std::max(worst_u, std::max(u(i) - d.u_hi(i), d.u_lo(i) - u(i)));
        const double r = u(i) - up(i);
        worst_rate = std::max(worst_rate, std::max(r - d.du_hi(i), d.du_lo(i) - r));
      }
      const bool hard_feasible = g_ref.solve(d, x, up, false, sw, sl).status == qp::Status::kOptimal;
      VecD xn = d.A * x + d.B * u;
      if (hard_feasible) {
        ++feasible_steps;
        for (int i = 0; i < d.nx; ++i)
          worst_state = std::max(worst_state, std::max(xn(i) - d.x_hi(i), d.x_lo(i) - xn(i)));
      }
      if (disturbed)
        for (int i = 0; i < d.nx; ++i) xn(i) += 0.3 * N(g);
      x = xn;
      up = u;
      ++steps;
    }
  }
  std::printf(
      "\n  %d steps (%d with active bounds, %d hard-feasible): worst input violation %.1e, "
      "rate %.1e, state (hard-feasible steps) %.1e\n",
      steps, active_steps, feasible_steps, worst_u, worst_rate, worst_state);
  CHECK_TRUE(worst_u <= 1e-9 && worst_rate <= 1e-9 && worst_state <= 1e-7);
  CHECK_TRUE(active_steps > 300 && feasible_steps > 1000 && feasible_steps < steps);
}
