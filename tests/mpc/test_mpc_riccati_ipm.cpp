// The multiple-shooting QP solved by the Riccati interior-point method (core/mpc/riccati_ipm.h):
//  - against the condensed QP (core/qp, an independent formulation and method) on random LTI
//    and LTV problems with hard input and state bounds and references;
//  - the quadrotor benchmark's closed loop against u0_exact (double);
//  - memory: the object grows by the same number of bytes per stage (linear in the horizon) and
//    fits 48 KB at NH = 30 in double;
//  - bad input and infeasible bounds give statuses; zero heap.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "alloc_counter.h"
#include "core/mpc/linear_mpc.h"
#include "core/mpc/riccati_mpc.h"
#include "mpc_test_util.h"
#include "quadrotor_data.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
using test::MatD;
using test::VecD;
using Ipm = mpc::RiccatiMpc<double, 4, 2, 8, 4, true>;
using Cond = mpc::LinearMpc<double, mpc::MpcSize<4, 2, 4, 8, 4, 0, true>>;
std::unique_ptr<Ipm> g_ipm = std::make_unique<Ipm>();
std::unique_ptr<Cond> g_cond = std::make_unique<Cond>();

void load_ipm(const test::LtiData& d, const VecD& xr, Ipm& m) {
  CHECK_TRUE(m.resize(d.nx, d.nu, d.P));
  for (int k = 0; k < d.P; ++k)
    for (int i = 0; i < d.nx; ++i) {
      for (int j = 0; j < d.nx; ++j) m.A(k, i, j) = d.Ak(k)(i, j);
      for (int j = 0; j < d.nu; ++j) m.B(k, i, j) = d.Bk(k)(i, j);
      if (d.has_c) m.c(k, i) = d.ck(k)(i);
      m.x_lo(k + 1, i) = d.x_lo(i);
      m.x_hi(k + 1, i) = d.x_hi(i);
    }
  for (int k = 0; k < d.P; ++k)
    for (int i = 0; i < d.nu; ++i) {
      m.u_lo(k, i) = d.ulo(k)(i);
      m.u_hi(k, i) = d.uhi(k)(i);
    }
  for (int i = 0; i < d.nx; ++i)
    for (int j = 0; j < d.nx; ++j) {
      m.Q(i, j) = d.Q(i, j);
      m.Pf(i, j) = d.Pf(i, j);
    }
  for (int i = 0; i < d.nu; ++i)
    for (int j = 0; j < d.nu; ++j) m.R(i, j) = d.R(i, j);
  if (d.has_x_T)
    for (int i = 0; i < d.nx; ++i) {
      m.x_ref(i) = xr(i);
      m.x_T(i) = d.x_T(i);
    }
}

}  // namespace

TEST_GROUP(MpcRiccatiIpm){};

TEST(MpcRiccatiIpm, EqualsTheCondensedQp) {
  std::mt19937 g(61);
  std::uniform_int_distribution<int> dx(1, 4), du(1, 2), dp(1, 8);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N(0, 1);
  int compared = 0, active = 0, max_it = 0;
  double worst = 0, worst_cost = 0;
  for (int t = 0; t < 300; ++t) {
    test::RandomLtiOptions o;
    o.nx = dx(g);
    o.nu = du(g);
    o.P = dp(g);
    o.input_bounds = true;
    o.state_bounds = U(g) < 0.5;
    test::LtiData d = test::random_lti(g, o);
    if (U(g) < 0.5) test::make_time_varying(g, d, 0.2);
    if (U(g) < 0.4) {  // a constant state reference and a terminal target
      d.has_x_T = d.has_y_ref = true;
      for (int i = 0; i < d.nx; ++i) d.x_T(i) = 0.5 * N(g);
      for (int k = 0; k < d.P; ++k) d.y_ref.col(k) = d.x_T;
    }
    VecD x0(d.nx);
    for (int i = 0; i < d.nx; ++i) x0(i) = N(g);
    CHECK_TRUE(test::load(d, *g_cond));
    g_cond->options().soft_state_constraints = false;
    LONGS_EQUAL(0, static_cast<int>(g_cond->build()));
    double xa[4];
    for (int i = 0; i < d.nx; ++i) xa[i] = x0(i);
    if (g_cond->solve(xa) != mpc::Status::kOptimal) continue;  // infeasible: compared below
    double uc[16];
    const double cost = g_cond->predict(nullptr, 0, uc, 2);
    load_ipm(d, d.x_T, *g_ipm);
    const mpc::Status ist = g_ipm->solve(xa);
    LONGS_EQUAL(0, static_cast<int>(ist));
    ++compared;
    active += g_cond->iterations() > 0;
    max_it = std::max(max_it, g_ipm->iterations());
    const double scale = 1 + VecD::Map(uc, 2 * d.P).cwiseAbs().maxCoeff();
    for (int k = 0; k < d.P; ++k)
      for (int i = 0; i < d.nu; ++i) worst = std::max(worst, std::fabs(g_ipm->input(k)[i] - uc[k * 2 + i]) / scale);
    worst_cost = std::max(worst_cost, std::fabs(g_ipm->objective() - cost) / (1 + std::fabs(cost)));
  }
  std::printf(
      "\n  Riccati IPM vs condensed QP: %d problems (%d with active bounds), input error %.1e, "
      "cost %.1e, at most %d iterations\n",
      compared, active, worst, worst_cost, max_it);
  CHECK_TRUE(compared > 200 && active > 100);
  CHECK_TRUE(worst <= 1e-8);
  CHECK_TRUE(worst_cost <= 1e-10);
}

template <int NH>
double quadrotor_loop(int* max_iterations) {
  auto m = std::make_unique<mpc::RiccatiMpc<double, 12, 4, NH - 1>>();
  const test::QuadrotorBenchmark b = test::load_quadrotor(HQPCTL_MPC_DATA, NH);
  CHECK_TRUE(b.ok);
  m->resize(12, 4, NH - 1);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      m->A(i, j) = b.A[i][j];
      m->Q(i, j) = b.Q[i][j];
      m->Pf(i, j) = b.Pf[i][j];
    }
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 4; ++j) m->B(i, j) = b.B[i][j];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m->R(i, j) = b.R[i][j];
    m->u_lo(i) = b.umin;
    m->u_hi(i) = b.umax;
  }
  double err = 0;
  *max_iterations = 0;
  for (int s = 0; s < 100; ++s) {
    LONGS_EQUAL(0, static_cast<int>(m->solve(b.states[static_cast<size_t>(s)].data())));
    *max_iterations = std::max(*max_iterations, m->iterations());
    for (int i = 0; i < 4; ++i)
      err = std::max(err, std::fabs(m->u0()[i] - b.u0_exact[static_cast<size_t>(s)][static_cast<size_t>(i)]));
  }
  return err;
}

TEST(MpcRiccatiIpm, QuadrotorBenchmarkAccuracy) {
  int it10 = 0, it20 = 0, it30 = 0;
  const double e10 = quadrotor_loop<10>(&it10), e20 = quadrotor_loop<20>(&it20), e30 = quadrotor_loop<30>(&it30);
  std::printf(
      "\n  quadrotor by the Riccati IPM: u0 error %.1e / %.1e / %.1e at NH = 10 / 20 / 30, at most "
      "%d / %d / %d iterations\n",
      e10, e20, e30, it10, it20, it30);
  CHECK_TRUE(e10 <= 1e-9 && e20 <= 1e-9 && e30 <= 1e-9);
}

TEST(MpcRiccatiIpm, MemoryIsLinearInTheHorizon) {
  const long s9 = sizeof(mpc::RiccatiMpc<double, 12, 4, 9>);
  const long s19 = sizeof(mpc::RiccatiMpc<double, 12, 4, 19>);
  const long s29 = sizeof(mpc::RiccatiMpc<double, 12, 4, 29>);
  std::printf("\n  RiccatiMpc<double, 12, 4, P>: %ld / %ld / %ld bytes at P = 9 / 19 / 29 (%ld per stage)\n", s9, s19,
              s29, (s29 - s19) / 10);
  LONGS_EQUAL(s19 - s9, s29 - s19);  // the same bytes per stage: linear
  CHECK_TRUE(s29 <= 48 * 1024);
}

TEST(MpcRiccatiIpm, BadInputAndInfeasibleBounds) {
  test::LtiData d;
  std::mt19937 g(62);
  test::RandomLtiOptions o;
  o.nx = 3;
  o.nu = 1;
  o.P = 5;
  o.input_bounds = true;
  d = test::random_lti(g, o);
  load_ipm(d, d.x_T, *g_ipm);
  const double nan_x[3] = {0, std::nan(""), 0};
  LONGS_EQUAL(static_cast<int>(mpc::Status::kInvalidInput), static_cast<int>(g_ipm->solve(nan_x)));
  CHECK_TRUE(std::isfinite(g_ipm->u0()[0]));
  g_ipm->u_lo(0, 0) = 2;  // lower above upper
  g_ipm->u_hi(0, 0) = 1;
  const double x[3] = {1, 0, 0};
  LONGS_EQUAL(static_cast<int>(mpc::Status::kInvalidInput), static_cast<int>(g_ipm->solve(x)));
  load_ipm(d, d.x_T, *g_ipm);
  for (int k = 1; k <= 5; ++k) {  // x_1[0] in [10, 11] from x0 = 0 with |u| < 1: infeasible
    g_ipm->x_lo(k, 0) = 10;
    g_ipm->x_hi(k, 0) = 11;
  }
  const mpc::Status st = g_ipm->solve(x);
  CHECK_TRUE(st != mpc::Status::kOptimal);
  for (int k = 0; k < 5; ++k) CHECK_TRUE(std::isfinite(g_ipm->input(k)[0]));
  // zero heap over valid, invalid and infeasible solves
  load_ipm(d, d.x_T, *g_ipm);
  test::AllocationCounter c;
  for (int r = 0; r < 10; ++r) g_ipm->solve(x);
  g_ipm->solve(nan_x);
  LONGS_EQUAL(0, c.allocations());
}
