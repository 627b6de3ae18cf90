// Zero heap allocations in every core/mpc path, counted by the malloc/operator-new hooks of
// tests/support: LTI build (both forms), warm and shortcut steps, reference updates, bad input,
// infeasible steps, float.
#include <memory>

#include "alloc_counter.h"
#include "core/mpc/linear_mpc.h"
#include "core/mpc/nonlinear_mpc.h"
#include "core/mpc/unicycle_fleet.h"
#include "unicycle_model.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
using Size = mpc::MpcSize<3, 2, 3, 10, 3, 2>;
mpc::LinearMpc<double, Size> g_mpc;  // static storage: no allocation to set up
mpc::LinearMpc<float, Size> g_mpcf;
test::Unicycle<double> g_unicycle;
using NlSize = mpc::MpcSize<3, 2, 2, 15, 0, 0, true>;
mpc::NonlinearMpc<double, NlSize> g_nl(g_unicycle);
mpc::UnicycleFleet<double, 3, 5> g_fleet;

template <typename Mpc>
void set_up(Mpc& m) {
  using T = typename Mpc::Scalar;
  m.resize(3, 2, 3, 10);
  const T A[3][3] = {{T(1), T(0.1), T(0)}, {T(0), T(1), T(0.05)}, {T(0), T(0), T(0.95)}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m.A(i, j) = A[i][j];
    m.Q(i, i) = T(1);
    m.Pf(i, i) = T(10);
    m.x_lo(i) = T(-2);
    m.x_hi(i) = T(2);
  }
  m.B(1, 0) = T(0.1);
  m.B(2, 1) = T(0.1);
  for (int i = 0; i < 2; ++i) {
    m.R(i, i) = T(0.1);
    m.S(i, i) = T(0.05);
    m.u_lo(i) = T(-1);
    m.u_hi(i) = T(1);
    m.du_lo(i) = T(-0.3);
    m.du_hi(i) = T(0.3);
  }
}
}  // namespace

TEST_GROUP(MpcAllocations){};

TEST(MpcAllocations, NoHeapInAnyPath) {
  CHECK_TRUE(test::heap_counting_active());
  test::AllocationCounter c;
  int steps = 0, shortcuts = 0, constrained = 0;
  for (mpc::Form form : {mpc::Form::kFactored, mpc::Form::kInputs}) {
    set_up(g_mpc);
    g_mpc.options().form = form;
    LONGS_EQUAL(0, static_cast<int>(g_mpc.build()));
    double x[3] = {1.8, 0.5, -1.0};
    double u[2] = {0, 0};
    for (int k = 0; k < 60; ++k) {
      if (k == 30) {
        const double sp[3] = {0.5, 0, 0};
        g_mpc.set_setpoint(sp, sp);
        LONGS_EQUAL(0, static_cast<int>(g_mpc.update_references()));
      }
      LONGS_EQUAL(0, static_cast<int>(g_mpc.solve(x, u)));
      shortcuts += g_mpc.shortcut();
      constrained += g_mpc.iterations() > 0;
      u[0] = g_mpc.u0()[0];
      u[1] = g_mpc.u0()[1];
      const double xn[3] = {x[0] + 0.1 * x[1], x[1] + 0.05 * x[2] + 0.1 * u[0], 0.95 * x[2] + 0.1 * u[1]};
      for (int i = 0; i < 3; ++i) x[i] = xn[i];
      ++steps;
    }
    double xs[11 * 3], us[10 * 2];
    g_mpc.predict(xs, 3, us, 2);
  }
  // infeasible (hard) and invalid input
  set_up(g_mpc);
  g_mpc.options().soft_state_constraints = false;
  g_mpc.x_hi(0) = 0.1;
  g_mpc.build();
  const double far[3] = {3, 1, 0};
  LONGS_EQUAL(static_cast<int>(mpc::Status::kInfeasible), static_cast<int>(g_mpc.solve(far)));
  g_mpc.A(0, 0) = 1e300 * 1e300;
  g_mpc.build();
  // float
  set_up(g_mpcf);
  LONGS_EQUAL(0, static_cast<int>(g_mpcf.build()));
  const float xf[3] = {1.8f, 0.5f, -1.0f};
  for (int k = 0; k < 10; ++k) g_mpcf.solve(xf);
  // nonlinear (LTV rebuilt every step), every linearization point, numeric Jacobians too
  g_nl.resize(2, 15);
  g_nl.C(0, 0) = g_nl.C(1, 1) = 1;
  g_nl.Q(0, 0) = g_nl.Q(1, 1) = 10;
  g_nl.Pf(0, 0) = g_nl.Pf(1, 1) = 10;
  g_nl.R(0, 0) = g_nl.R(1, 1) = 0.1;
  g_nl.u_lo(0) = -1;
  g_nl.u_hi(0) = 1;
  for (int k = 1; k < 15; ++k) g_nl.y_ref(k, 0) = 1;
  double xn[3] = {0, 0, 0.3}, un[2] = {0, 0};
  for (int k = 0; k < 16; ++k) {
    g_nl.settings().point = static_cast<mpc::LinearizationPoint>(k % 4);
    g_nl.settings().iterations = 1 + k % 2;
    g_unicycle.analytic = k < 8;
    LONGS_EQUAL(0, static_cast<int>(g_nl.solve(xn, un)));
    un[0] = g_nl.u0()[0];
    un[1] = g_nl.u0()[1];
    for (int i = 0; i < 3; ++i) xn[i] = g_nl.simulated_state(1)[i];
  }
  // the fleet (HQP-MPC over core/hqp)
  double qf[9] = {0, 0, 0, 1, 0.2, 1.0, -0.5, 0.8, 2.0};
  for (int k = 0; k < 10; ++k) {
    for (int j = 0; j <= 5; ++j) g_fleet.centroid_ref(j, 0) = 0.1 * (k + j);
    g_fleet.step(qf);
    for (int i = 0; i < 3; ++i) qf[3 * i] += 0.1 * g_fleet.u0()[2 * i];
  }
  const double bad[9] = {0, 0, 0, 0, 0, 0, 0, 0, 1e300 * 1e300};
  LONGS_EQUAL(static_cast<int>(hqp::Status::kInvalidInput), static_cast<int>(g_fleet.step(bad)));
  LONGS_EQUAL(0, c.allocations());
  CHECK_TRUE(steps == 120 && shortcuts > 10 && constrained > 10);
}
