// HQP-MPC (multiple shooting, core/hqp): the linearized dynamics as the top priority.
//  - With hard limits in level 0 and the MPC cost as level 1, the hierarchy is the MPC QP: the
//    same optimal inputs as the condensed forms (an independent formulation);
//  - priorities: whatever lower levels ask (conflicting, huge, contradictory tasks on states
//    and inputs), the dynamics rows and the level-0 limits hold;
//  - core/hqp's warm start across periods gives the cold answers.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "core/mpc/hqp_mpc.h"
#include "core/mpc/linear_mpc.h"
#include "mpc_test_util.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
using test::MatD;
using test::VecD;
using Hmpc = mpc::HqpMpc<double, 4, 2, 6, 3, 80, 60>;
using Size = mpc::MpcSize<4, 2, 4, 6, 4, 0>;
std::unique_ptr<Hmpc> g_h = std::make_unique<Hmpc>();
std::unique_ptr<mpc::LinearMpc<double, Size>> g_c = std::make_unique<mpc::LinearMpc<double, Size>>();

// Upper Cholesky factor rows: W = L L', 1/2 e'We = 1/2 |L' e|^2.
MatD root(const MatD& W) { return MatD(W.llt().matrixL()).transpose(); }

// Level 0: dynamics and hard limits; level 1: the MPC cost as least-squares rows.
void mpc_stack(const test::LtiData& d, const VecD& x0, const VecD& up) {
  CHECK_TRUE(g_h->resize(d.nx, d.nu, d.P));
  for (int k = 0; k < d.P; ++k)
    for (int i = 0; i < d.nx; ++i) {
      for (int j = 0; j < d.nx; ++j) g_h->A(k, i, j) = d.A(i, j);
      for (int j = 0; j < d.nu; ++j) g_h->B(k, i, j) = d.B(i, j);
      g_h->c(k, i) = d.has_c ? d.c(i) : 0.0;
    }
  double x[4];
  for (int i = 0; i < d.nx; ++i) x[i] = x0(i);
  CHECK_TRUE(g_h->begin(x));
  auto& s = g_h->stack();
  for (int k = 0; k < d.P; ++k)
    for (int i = 0; i < d.nu; ++i)
      if (d.u_lo(i) > -test::kInf || d.u_hi(i) < test::kInf)
        s.add_inequality(d.u_lo(i), d.u_hi(i))[g_h->u_index(k, i)] = 1;
  for (int k = 1; k <= d.P; ++k)
    for (int i = 0; i < d.nx; ++i)
      if (d.x_lo(i) > -test::kInf || d.x_hi(i) < test::kInf)
        s.add_inequality(d.x_lo(i), d.x_hi(i))[g_h->x_index(k, i)] = 1;
  s.add_level();
  const MatD LQ = root(d.Q), LR = root(d.R), LP = root(d.Pf);
  for (int k = 1; k < d.P; ++k) {
    const MatD LC = LQ * d.C;
    const VecD b = d.has_y_ref ? VecD(LQ * d.y_ref.col(k - 1)) : VecD::Zero(d.ny);
    for (int i = 0; i < d.ny; ++i) {
      double* row = s.add_equality(b(i));
      for (int j = 0; j < d.nx; ++j) row[g_h->x_index(k, j)] = LC(i, j);
    }
  }
  const VecD bT = d.has_x_T ? VecD(LP * d.x_T) : VecD::Zero(d.nx);
  for (int i = 0; i < d.nx; ++i) {
    double* row = s.add_equality(bT(i));
    for (int j = 0; j < d.nx; ++j) row[g_h->x_index(d.P, j)] = LP(i, j);
  }
  for (int k = 0; k < d.P; ++k) {
    const VecD bu = d.has_u_ref ? VecD(LR * d.u_ref.col(k)) : VecD::Zero(d.nu);
    for (int i = 0; i < d.nu; ++i) {
      double* row = s.add_equality(bu(i));
      for (int j = 0; j < d.nu; ++j) row[g_h->u_index(k, j)] = LR(i, j);
    }
    if (d.has_S) {
      const MatD LS = root(d.S);
      const VecD b = k == 0 ? VecD(LS * up) : VecD::Zero(d.nu);
      for (int i = 0; i < d.nu; ++i) {
        double* row = s.add_equality(b(i));
        for (int j = 0; j < d.nu; ++j) {
          row[g_h->u_index(k, j)] = LS(i, j);
          if (k > 0) row[g_h->u_index(k - 1, j)] = -LS(i, j);
        }
      }
    }
  }
}

}  // namespace

TEST_GROUP(MpcHqp){};

TEST(MpcHqp, DynamicsOnTopAndTheCostBelowIsTheMpcQp) {
  std::mt19937 g(51);
  std::uniform_int_distribution<int> dx(1, 4), du(1, 2), dp(1, 6);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N(0, 1);
  int compared = 0, active = 0;
  double worst = 0, worst_dyn = 0;
  for (int t = 0; t < 200; ++t) {
    test::RandomLtiOptions o;
    o.nx = dx(g);
    o.nu = du(g);
    o.P = dp(g);
    o.rate_weight = U(g) < 0.4;
    o.affine = U(g) < 0.4;
    o.references = U(g) < 0.4;
    o.input_bounds = true;
    o.state_bounds = U(g) < 0.4;
    const test::LtiData d = test::random_lti(g, o);
    VecD x0(d.nx), up(d.nu);
    for (int i = 0; i < d.nx; ++i) x0(i) = N(g);
    for (int i = 0; i < d.nu; ++i) up(i) = 0.2 * N(g);
    CHECK_TRUE(test::load(d, *g_c));
    g_c->options().soft_state_constraints = false;
    LONGS_EQUAL(0, static_cast<int>(g_c->build()));
    double xa[4], ua[2];
    for (int i = 0; i < d.nx; ++i) xa[i] = x0(i);
    for (int i = 0; i < d.nu; ++i) ua[i] = up(i);
    if (g_c->solve(xa, ua) != mpc::Status::kOptimal) continue;  // infeasible: the hierarchy relaxes it
    double uc[12];
    g_c->predict(nullptr, 0, uc, 2);
    mpc_stack(d, x0, up);
    LONGS_EQUAL(0, static_cast<int>(g_h->solve()));
    ++compared;
    active += g_c->iterations() > 0;
    const double scale = 1 + VecD::Map(uc, 2 * d.P).cwiseAbs().maxCoeff();
    double e = 0;
    for (int k = 0; k < d.P; ++k)
      for (int i = 0; i < d.nu; ++i) e = std::max(e, std::fabs(g_h->u(k, i) - uc[k * 2 + i]) / scale);
    worst = std::max(worst, e);
    worst_dyn = std::max(worst_dyn, g_h->dynamics_residual());
  }
  std::printf(
      "\n  HQP-MPC vs condensed: %d problems (%d with active limits), worst input error %.1e, "
      "dynamics residual %.1e\n",
      compared, active, worst, worst_dyn);
  CHECK_TRUE(compared > 150 && active > 80);
  CHECK_TRUE(worst <= 1e-7);
  CHECK_TRUE(worst_dyn <= 1e-10);
}

TEST(MpcHqp, LowerTasksNeverBendTheDynamics) {
  std::mt19937 g(52);
  std::normal_distribution<double> N(0, 1);
  std::uniform_int_distribution<int> pick(0, 5);
  double worst_dyn = 0, worst_limit = 0;
  int nontrivial = 0;
  for (int t = 0; t < 150; ++t) {
    test::RandomLtiOptions o;
    o.nx = 4;
    o.nu = 2;
    o.P = 6;
    const test::LtiData d = test::random_lti(g, o);
    VecD x0(4);
    for (int i = 0; i < 4; ++i) x0(i) = N(g);
    mpc_stack(d, x0, VecD::Zero(2));  // dynamics + input limits, cost; then conflicting tasks:
    auto& s = g_h->stack();
    for (int level = 0; level < 2; ++level) {
      s.add_level();
      for (int r = 0; r < 10; ++r) {
        const int k = 1 + pick(g) % 6, i = pick(g) % 4;
        if (r % 2)
          s.add_equality(100 * N(g), 1e6)[g_h->x_index(k, i)] = 1;  // huge state demands
        else
          s.add_inequality(50.0, 1e20)[g_h->u_index(k - 1, i % 2)] = 1;  // inputs beyond limits
      }
    }
    LONGS_EQUAL(0, static_cast<int>(g_h->solve()));
    worst_dyn = std::max(worst_dyn, g_h->dynamics_residual() / (1 + 100));
    for (int k = 0; k < 6; ++k)
      for (int i = 0; i < 2; ++i) {
        const double u = g_h->u(k, i);
        worst_limit = std::max(worst_limit, std::max(u - d.u_hi(i), d.u_lo(i) - u));
      }
    nontrivial += g_h->solver().level(3).ineq_violation_sq > 1.0;  // the tasks could not be met
  }
  std::printf(
      "\n  conflicting tasks: dynamics residual %.1e (relative), input limit violation %.1e, "
      "%d/150 stacks with unmet lower tasks\n",
      worst_dyn, worst_limit, nontrivial);
  CHECK_TRUE(worst_dyn <= 1e-10);
  CHECK_TRUE(worst_limit <= 1e-9);
  CHECK_TRUE(nontrivial > 100);
}

TEST(MpcHqp, WarmStartAcrossPeriodsGivesTheColdAnswer) {
  std::mt19937 g(53);
  std::normal_distribution<double> N(0, 1);
  test::RandomLtiOptions o;
  o.nx = 4;
  o.nu = 2;
  o.P = 6;
  o.input_bounds = true;
  const test::LtiData d = test::random_lti(g, o);
  VecD x(4);
  for (int i = 0; i < 4; ++i) x(i) = 2 * N(g);
  std::unique_ptr<Hmpc> cold = std::make_unique<Hmpc>();
  long warm_it = 0, cold_it = 0;
  double worst = 0;
  for (int t = 0; t < 60; ++t) {
    mpc_stack(d, x, VecD::Zero(2));
    LONGS_EQUAL(0, static_cast<int>(g_h->solve()));
    warm_it += g_h->solver().total_iterations();
    // the same stack, solved cold
    cold->solver().forget_warm_start();
    LONGS_EQUAL(0, static_cast<int>(cold->solver().solve(g_h->stack())));
    cold_it += cold->solver().total_iterations();

    for (int j = 0; j < g_h->num_variables(); ++j)
      worst = std::max(worst, std::fabs(g_h->solver().x()[j] - cold->solver().x()[j]));
    VecD u(2);
    u << g_h->u(0, 0), g_h->u(0, 1);
    x = d.A * x + d.B * u + 0.05 * VecD::Random(4);
  }
  std::printf("\n  HQP-MPC warm start: %ld QP steps warm, %ld cold, max |z warm - z cold| %.1e\n", warm_it, cold_it,
              worst);
  CHECK_TRUE(worst <= 1e-8);
  CHECK_TRUE(warm_it < cold_it);
}
