// The embedded-MPC benchmark (tests/data/mpc_quadrotor/README.md) on the host: the benchmark's
// 100 measured states in order, warm-started from the previous step (step 0 cold), against the
// exact first inputs u0_exact and the exact input sequences U_exact, at NH = 10, 20, 30 knot
// points; double (<= 1e-9 on u_0, the bound) and float (<= 1e-4, its target).
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/mpc/linear_mpc.h"
#include "quadrotor_data.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;

struct LoopResult {
  double u0_error = 0;   ///< max |u_0 - u0_exact|
  double seq_error = 0;  ///< max |u_k - U_exact| over the whole sequence
  int optimal = 0;
  int shortcuts = 0;
  int max_iterations = 0;
  double max_violation = 0;  ///< of the input box, predicted sequence
};

template <typename T, int NH>
LoopResult closed_loop(mpc::Form form) {
  using Size = mpc::MpcSize<12, 4, 12, NH - 1>;
  auto mpc_ = std::make_unique<mpc::LinearMpc<T, Size>>();
  const test::QuadrotorBenchmark b = test::load_quadrotor(HQPCTL_MPC_DATA, NH);
  LoopResult r;
  CHECK_TRUE(b.ok);
  CHECK_TRUE(test::load_quadrotor_model(b, *mpc_));
  mpc_->options().form = form;
  LONGS_EQUAL(0, static_cast<int>(mpc_->build()));
  T u[4 * (NH - 1)];
  for (int s = 0; s < 100; ++s) {
    T x[12];
    for (int i = 0; i < 12; ++i) x[i] = T(b.states[static_cast<size_t>(s)][static_cast<size_t>(i)]);
    if (mpc_->solve(x) == mpc::Status::kOptimal) ++r.optimal;
    r.shortcuts += mpc_->shortcut();
    r.max_iterations = std::max(r.max_iterations, mpc_->iterations());
    for (int i = 0; i < 4; ++i)
      r.u0_error = std::max(r.u0_error, std::fabs(static_cast<double>(mpc_->u0()[i]) -
                                                  b.u0_exact[static_cast<size_t>(s)][static_cast<size_t>(i)]));
    mpc_->predict(nullptr, 0, u, 4);
    for (int j = 0; j < 4 * (NH - 1); ++j) {
      const double v = static_cast<double>(u[j]);
      r.seq_error = std::max(r.seq_error, std::fabs(v - b.U_exact[static_cast<size_t>(s)][static_cast<size_t>(j)]));
      r.max_violation = std::max(r.max_violation, std::max(v - b.umax, b.umin - v));
    }
  }
  std::printf(
      "\n  NH=%d %s %s: u0 error %.2e, sequence error %.2e, %d optimal, %d shortcuts, max %d QP "
      "steps, box violation %.1e",
      NH, sizeof(T) == 8 ? "double" : "float", form == mpc::Form::kFactored ? "factored" : "inputs", r.u0_error,
      r.seq_error, r.optimal, r.shortcuts, r.max_iterations, r.max_violation);
  return r;
}

template <int NH>
void check_horizon() {
  const LoopResult d = closed_loop<double, NH>(mpc::Form::kFactored);
  LONGS_EQUAL(100, d.optimal);
  CHECK_TRUE(d.u0_error <= 1e-9);
  CHECK_TRUE(d.seq_error <= 1e-8);
  CHECK_TRUE(d.max_violation <= 1e-12);
  CHECK_TRUE(d.shortcuts > 30 && d.shortcuts < 100);                  // bounds active in 35-38 steps
  const LoopResult di = closed_loop<double, NH>(mpc::Form::kInputs);  // the slides' form
  LONGS_EQUAL(100, di.optimal);
  CHECK_TRUE(di.u0_error <= 1e-9);
  const LoopResult f = closed_loop<float, NH>(mpc::Form::kFactored);
  LONGS_EQUAL(100, f.optimal);
  CHECK_TRUE(f.u0_error <= 1e-4);
  // core/qp's float feasibility tolerance, 1e-5 (1 + |bound|), plus the rounding of the
  // rollout that recomputes the sequence from w (u_0 itself: within the tolerance)
  CHECK_TRUE(f.max_violation <= 5e-5);
}

}  // namespace

TEST_GROUP(MpcQuadrotor){};

TEST(MpcQuadrotor, ClosedLoopNh10) { check_horizon<10>(); }
TEST(MpcQuadrotor, ClosedLoopNh20) { check_horizon<20>(); }
TEST(MpcQuadrotor, ClosedLoopNh30) { check_horizon<30>(); }

// Float in the input form (the slides' condensed Hessian, cond 2.8e5 at NH = 20): what the
// factored form avoids. Not a requirement; measured so the comparison in README.md is tested.
TEST(MpcQuadrotor, FloatInputFormLosesAccuracy) {
  const LoopResult f = closed_loop<float, 20>(mpc::Form::kInputs);
  const LoopResult ff = closed_loop<float, 20>(mpc::Form::kFactored);
  CHECK_TRUE(f.u0_error > 100 * ff.u0_error);  // the factored form's conditioning is the gain
}

// The quadrotor example: hovering (deviation 0), then a setpoint change of the position to
// (1.5, -1.0, 0.8) m applied as a reference (y_ref = x_T = setpoint) without rebuilding the
// matrices. Closed loop of the linear model, 250 steps (5 s): the inputs stay in the box and the
// position settles at the setpoint (the setpoint is an equilibrium with u = 0).
template <typename T>
void setpoint_change(double* final_error, double* worst_box, int* saturated) {
  using Size = mpc::MpcSize<12, 4, 12, 19>;
  auto m = std::make_unique<mpc::LinearMpc<T, Size>>();
  const test::QuadrotorBenchmark b = test::load_quadrotor(HQPCTL_MPC_DATA, 20);
  CHECK_TRUE(test::load_quadrotor_model(b, *m));
  LONGS_EQUAL(0, static_cast<int>(m->build()));
  T x[12] = {};
  *worst_box = 0;
  *saturated = 0;
  for (int s = 0; s < 250; ++s) {
    if (s == 20) {
      T sp[12] = {};
      sp[0] = T(1.5);
      sp[1] = T(-1.0);
      sp[2] = T(0.8);
      m->set_setpoint(sp, sp);
      LONGS_EQUAL(0, static_cast<int>(m->update_references()));
    }
    LONGS_EQUAL(0, static_cast<int>(m->solve(x)));
    T xn[12];
    for (int i = 0; i < 12; ++i) {
      double v = 0;
      for (int j = 0; j < 12; ++j) v += b.A[i][j] * static_cast<double>(x[j]);
      for (int j = 0; j < 4; ++j) v += b.B[i][j] * static_cast<double>(m->u0()[j]);
      xn[i] = T(v);
    }
    bool sat = false;
    for (int j = 0; j < 4; ++j) {
      const double u = static_cast<double>(m->u0()[j]);
      *worst_box = std::max(*worst_box, std::fabs(u) - 0.5);
      sat = sat || std::fabs(u) > 0.5 - 1e-6;
    }
    *saturated += sat;
    for (int i = 0; i < 12; ++i) x[i] = xn[i];
  }
  const double sp[3] = {1.5, -1.0, 0.8};
  *final_error = 0;
  for (int i = 0; i < 3; ++i) *final_error = std::max(*final_error, std::fabs(static_cast<double>(x[i]) - sp[i]));
}

TEST(MpcQuadrotor, HoverThenSetpointChange) {
  double err = 0, box = 0, errf = 0, boxf = 0;
  int sat = 0, satf = 0;
  setpoint_change<double>(&err, &box, &sat);
  setpoint_change<float>(&errf, &boxf, &satf);
  std::printf(
      "\n  setpoint change: final position error %.1e (float %.1e), box violation %.1e (float %.1e), "
      "%d steps saturated\n",
      err, errf, box, boxf, sat);
  CHECK_TRUE(err < 1e-3 && errf < 1e-3);
  CHECK_TRUE(box <= 1e-12 && boxf <= 2e-5);
  CHECK_TRUE(sat >= 5);  // the step saturates the motors: the bounds are part of the answer
}
