// Linearization of a nonlinear model and the linearized (LTV) MPC on it.
//  - Discretizer: the RK4 step's Jacobian by the chain rule against central differences of the
//    same map in long double (independent), and the numeric path against the analytic one;
//  - the unicycle tracking a circle with the four linearization points of the slides, plant =
//    RK4 of the nonlinear model: tracking error and linearization error (the prediction of the
//    linearized model against the nonlinear rollout of the same inputs);
//  - linearizing around the previous trajectory converges: repeated linearize-and-solve passes
//    drive the linearization error to rounding level and the inputs to a fixed point.
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/mpc/discretize.h"
#include "core/mpc/nonlinear_mpc.h"
#include "unicycle_model.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
constexpr int kP = 20;
using Size = mpc::MpcSize<3, 2, 2, kP, 0, 0, true>;
test::Unicycle<double> g_model;
std::unique_ptr<mpc::NonlinearMpc<double, Size>> g_mpc = std::make_unique<mpc::NonlinearMpc<double, Size>>(g_model);

// RK4 step in long double (the reference of the Jacobian test).
void rk4_ld(const long double* x, const long double* u, long double dt, long double* out) {
  auto f = [&](const long double* s, long double* d) {
    d[0] = u[0] * std::cos(s[2]);
    d[1] = u[0] * std::sin(s[2]);
    d[2] = u[1];
  };
  long double k1[3], k2[3], k3[3], k4[3], s[3];
  f(x, k1);
  for (int i = 0; i < 3; ++i) s[i] = x[i] + 0.5L * dt * k1[i];
  f(s, k2);
  for (int i = 0; i < 3; ++i) s[i] = x[i] + 0.5L * dt * k2[i];
  f(s, k3);
  for (int i = 0; i < 3; ++i) s[i] = x[i] + dt * k3[i];
  f(s, k4);
  for (int i = 0; i < 3; ++i) out[i] = x[i] + dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

// Circle of radius 1 around the origin at angular speed 0.5 rad/s: position at time t.
void circle(double t, double* p) {
  p[0] = std::cos(0.5 * t);
  p[1] = std::sin(0.5 * t);
}

struct Run {
  double final_error = 0;     ///< mean position error over the last 40 steps
  double mean_lin_error = 0;  ///< mean linearization error per step
  int optimal = 0;
};

Run track(mpc::LinearizationPoint point, int steps, int passes) {
  constexpr double dt = 0.1;
  CHECK_TRUE(g_mpc->resize(2, kP));
  g_mpc->C(0, 0) = g_mpc->C(1, 1) = 1;
  g_mpc->Q(0, 0) = g_mpc->Q(1, 1) = 10;
  g_mpc->Pf(0, 0) = g_mpc->Pf(1, 1) = 50;
  g_mpc->R(0, 0) = 0.1;
  g_mpc->R(1, 1) = 0.05;
  g_mpc->u_lo(0) = -1.0;
  g_mpc->u_hi(0) = 1.0;
  g_mpc->u_lo(1) = -2.0;
  g_mpc->u_hi(1) = 2.0;
  g_mpc->settings().dt = dt;
  g_mpc->settings().point = point;
  g_mpc->settings().iterations = passes;
  double x[3] = {0.0, -0.5, 0.0};  // start inside the circle, heading +x
  for (int i = 0; i < 3; ++i) g_mpc->x_eq(i) = x[i];
  double u[2] = {0, 0};
  Run r;
  double err_sum = 0;
  for (int s = 0; s < steps; ++s) {
    const double t = s * dt;
    for (int k = 1; k < kP; ++k) circle(t + k * dt, &g_mpc->y_ref(k, 0));
    double pT[2];
    circle(t + kP * dt, pT);
    g_mpc->x_T(0) = pT[0];
    g_mpc->x_T(1) = pT[1];
    for (int k = 0; k <= kP; ++k) {  // desired trajectory: on the circle, tangent heading
      circle(t + k * dt, &g_mpc->x_des(k, 0));
      g_mpc->x_des(k, 2) = 0.5 * (t + k * dt) + M_PI / 2;
    }
    for (int k = 0; k < kP; ++k) {
      g_mpc->u_des(k, 0) = 0.5;
      g_mpc->u_des(k, 1) = 0.5;
    }
    if (g_mpc->solve(x, u) == mpc::Status::kOptimal) ++r.optimal;
    r.mean_lin_error += g_mpc->linearization_error() / steps;
    u[0] = g_mpc->u0()[0];
    u[1] = g_mpc->u0()[1];
    // plant: the nonlinear unicycle, RK4 in long double
    long double xl[3] = {x[0], x[1], x[2]}, ul[2] = {u[0], u[1]}, xn[3];
    rk4_ld(xl, ul, dt, xn);
    for (int i = 0; i < 3; ++i) x[i] = static_cast<double>(xn[i]);
    double p[2];
    circle(t + dt, p);
    if (s >= steps - 40) err_sum += std::hypot(x[0] - p[0], x[1] - p[1]) / 40;
  }
  r.final_error = err_sum;
  return r;
}

}  // namespace

TEST_GROUP(MpcNonlinear){};

TEST(MpcNonlinear, Rk4JacobianMatchesDifferencesOfTheStep) {
  double scratch[mpc::discretize_scratch_size(3, 2)];
  mpc::Discretizer<double> disc(scratch, 3, 2);
  test::Unicycle<double> numeric_model;
  numeric_model.analytic = false;
  double worst_chain = 0, worst_numeric = 0;
  for (int t = 0; t < 200; ++t) {
    const double x[3] = {std::sin(t * 1.3), std::cos(t * 0.7), 0.3 * t};
    const double u[2] = {std::sin(0.37 * t), 2 * std::cos(0.91 * t)};
    double A[9], B[6], An[9], Bn[6];
    for (mpc::Discretization d : {mpc::Discretization::kRk4, mpc::Discretization::kEuler}) {
      CHECK_TRUE(disc.linearize(g_model, d, 0.2, x, u, A, 3, B, 2, nullptr));
      CHECK_FALSE(disc.linearize(numeric_model, d, 0.2, x, u, An, 3, Bn, 2, nullptr));
      for (int i = 0; i < 9; ++i) worst_numeric = std::max(worst_numeric, std::fabs(A[i] - An[i]));
      for (int i = 0; i < 6; ++i) worst_numeric = std::max(worst_numeric, std::fabs(B[i] - Bn[i]));
    }
    disc.linearize(g_model, mpc::Discretization::kRk4, 0.2, x, u, A, 3, B, 2, nullptr);
    // reference: central differences of the RK4 step in long double, h = 1e-6
    const long double h = 1e-6L;
    for (int j = 0; j < 5; ++j) {
      long double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
      long double up[2] = {u[0], u[1]}, um[2] = {u[0], u[1]};
      if (j < 3) {
        xp[j] += h;
        xm[j] -= h;
      } else {
        up[j - 3] += h;
        um[j - 3] -= h;
      }
      long double fp[3], fm[3];
      rk4_ld(xp, up, 0.2L, fp);
      rk4_ld(xm, um, 0.2L, fm);
      for (int i = 0; i < 3; ++i) {
        const double g = static_cast<double>((fp[i] - fm[i]) / (2 * h));
        const double mine = j < 3 ? A[i * 3 + j] : B[i * 2 + (j - 3)];
        worst_chain = std::max(worst_chain, std::fabs(g - mine));
      }
    }
  }
  std::printf("\n  RK4 chain-rule Jacobian vs long-double differences %.1e; numeric vs analytic %.1e\n", worst_chain,
              worst_numeric);
  CHECK_TRUE(worst_chain <= 1e-9);
  CHECK_TRUE(worst_numeric <= 1e-8);
}

TEST(MpcNonlinear, UnicycleTracksACircleWithEveryLinearizationPoint) {
  const char* names[] = {"previous solution", "measured + previous input", "equilibrium", "desired trajectory"};
  Run runs[4];
  for (int p = 0; p < 4; ++p) {
    runs[p] = track(static_cast<mpc::LinearizationPoint>(p), 150, 1);
    std::printf("\n  %-26s: %d/150 optimal, tracking error (last 4 s) %.2e, mean linearization error %.2e", names[p],
                runs[p].optimal, runs[p].final_error, runs[p].mean_lin_error);
  }
  std::printf("\n");
  for (int p = 0; p < 4; ++p) LONGS_EQUAL(150, runs[p].optimal);
  // The default tracks, and its prediction is more faithful than that of the two other points
  // that track. The equilibrium's linearization cannot steer sideways (at v = 0 the heading
  // does not enter the position): it does not track, and its straight-line predictions are
  // trivially exact, so its linearization error says nothing.
  CHECK_TRUE(runs[0].final_error < 0.01 && runs[1].final_error < 0.01 && runs[3].final_error < 0.01);
  CHECK_TRUE(runs[2].final_error > 0.3);
  CHECK_TRUE(runs[0].mean_lin_error * 10 < runs[1].mean_lin_error);
  CHECK_TRUE(runs[0].mean_lin_error * 10 < runs[3].mean_lin_error);
}

TEST(MpcNonlinear, LinearizingAroundThePreviousTrajectoryConverges) {
  // 20 closed-loop steps (one pass each), then one step with 12 passes: each pass linearizes
  // around the previous pass's optimum re-simulated from the measured state. The prediction
  // error of a pass against the nonlinear rollout of its inputs, and the change of the inputs
  // between passes, shrink every pass (linearly: a Gauss-Newton SQP, whose Hessian leaves out
  // the dynamics' curvature; measured ratios about 0.1 and 0.35 per pass).
  track(mpc::LinearizationPoint::kPreviousSolution, 20, 1);  // sets up and runs 20 steps
  // step 21 from the state track() left behind: rerun the same loop for one more step
  g_mpc->settings().iterations = 12;
  const double t = 20 * 0.1;
  for (int k = 1; k < kP; ++k) circle(t + k * 0.1, &g_mpc->y_ref(k, 0));
  double x[3];
  for (int i = 0; i < 3; ++i) x[i] = g_mpc->simulated_state(1)[i];  // where the last input led (model = plant)
  const double u[2] = {g_mpc->u0()[0], g_mpc->u0()[1]};
  LONGS_EQUAL(0, static_cast<int>(g_mpc->solve(x, u)));
  std::printf("\n  passes at step 21: linearization error");
  for (int p = 0; p < 12; ++p) std::printf(" %.1e", g_mpc->pass_error(p));
  std::printf("\n                     input change      ");
  for (int p = 0; p < 12; ++p) std::printf(" %.1e", g_mpc->pass_step(p));
  std::printf("\n");
  for (int p = 1; p < 5; ++p) CHECK_TRUE(g_mpc->pass_error(p) < g_mpc->pass_error(p - 1));
  CHECK_TRUE(g_mpc->pass_error(0) > 1e-6);     // the single-pass prediction is not exact ...
  CHECK_TRUE(g_mpc->pass_error(11) <= 1e-12);  // ... the converged one is
  CHECK_TRUE(g_mpc->pass_step(11) <= 1e-6);
}
