// Bad input never gives NaN or a crash: NaN/Inf in the model, weights and measurements, bounds
// in the wrong order, sizes above capacity, hard constraints that cannot hold, a stage Hessian
// that is not definite, solving before building. Each gives its status, u_0 stays finite.
#include <cmath>
#include <limits>
#include <memory>

#include "core/mpc/linear_mpc.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
using Size = mpc::MpcSize<3, 2, 3, 6, 1, 1>;
using Mpc = mpc::LinearMpc<double, Size>;
std::unique_ptr<Mpc> g = std::make_unique<Mpc>();
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// A well-posed double integrator with a third, stable state.
void good(Mpc& m) {
  CHECK_TRUE(m.resize(3, 2, 3, 6));
  const double A[3][3] = {{1, 0.1, 0}, {0, 1, 0}, {0, 0, 0.9}};
  const double B[3][2] = {{0.005, 0}, {0.1, 0}, {0, 0.1}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m.A(i, j) = A[i][j];
    for (int j = 0; j < 2; ++j) m.B(i, j) = B[i][j];
    m.Q(i, i) = 1;
    m.Pf(i, i) = 10;
  }
  m.R(0, 0) = m.R(1, 1) = 0.1;
  m.u_lo(0) = m.u_lo(1) = -1;
  m.u_hi(0) = m.u_hi(1) = 1;
  m.options() = mpc::Options{};
}

bool u0_finite(const Mpc& m) { return std::isfinite(m.u0()[0]) && std::isfinite(m.u0()[1]); }

int build_status(Mpc& m) { return static_cast<int>(m.build()); }
constexpr int kInvalid = static_cast<int>(mpc::Status::kInvalidInput);

}  // namespace

TEST_GROUP(MpcErrors){};

TEST(MpcErrors, SolveBeforeBuild) {
  std::unique_ptr<Mpc> fresh = std::make_unique<Mpc>();
  const double x[3] = {1, 0, 0};
  LONGS_EQUAL(static_cast<int>(mpc::Status::kNotBuilt), static_cast<int>(fresh->solve(x)));
  good(*fresh);
  fresh->A(0, 0) = kNaN;
  LONGS_EQUAL(kInvalid, build_status(*fresh));
  LONGS_EQUAL(static_cast<int>(mpc::Status::kNotBuilt), static_cast<int>(fresh->solve(x)));
  CHECK_TRUE(u0_finite(*fresh));
}

TEST(MpcErrors, NonFiniteModelAndWeights) {
  for (int which = 0; which < 8; ++which)
    for (double bad : {kNaN, kInf, -kInf}) {
      good(*g);
      switch (which) {
        case 0:
          g->A(1, 2) = bad;
          break;
        case 1:
          g->B(2, 1) = bad;
          break;
        case 2:
          g->Q(0, 1) = bad;
          break;
        case 3:
          g->R(1, 0) = bad;
          break;
        case 4:
          g->Pf(2, 2) = bad;
          break;
        case 5:
          g->S(0, 0) = bad;
          break;
        case 6:
          g->c(1) = bad;
          break;
        case 7:
          g->C(2, 0) = bad;
          break;
      }
      LONGS_EQUAL(kInvalid, build_status(*g));
      CHECK_TRUE(u0_finite(*g));
    }
}

TEST(MpcErrors, BoundsInTheWrongOrderOrNaN) {
  for (int which = 0; which < 7; ++which) {
    good(*g);
    switch (which) {
      case 0:
        g->u_lo(0) = 2;
        break;  // l > u
      case 1:
        g->x_lo(1) = 1;
        g->x_hi(1) = -1;
        break;
      case 2:
        g->du_lo(0) = kNaN;
        break;
      case 3:
        g->u_hi(1) = kNaN;
        break;
      case 4:
        g->u_lo(0) = 1e20;
        g->u_hi(0) = 1e20;
        break;  // lower bound +inf
      case 5:
        g->x_hi(0) = -1e20;
        break;  // upper bound -inf
      case 6:
        g->du_lo(1) = 0.5;
        g->du_hi(1) = 0.4;
        break;
    }
    LONGS_EQUAL(kInvalid, build_status(*g));
  }
}

TEST(MpcErrors, OverCapacity) {
  good(*g);
  CHECK_FALSE(g->resize(4, 2, 3, 6));     // nx
  CHECK_FALSE(g->resize(3, 3, 3, 6));     // nu
  CHECK_FALSE(g->resize(3, 2, 4, 6));     // ny
  CHECK_FALSE(g->resize(3, 2, 3, 7));     // horizon
  CHECK_FALSE(g->resize(3, 2, 3, 6, 7));  // M > P
  CHECK_FALSE(g->resize(3, 2, 3, 0));
  // The capacity has room for one slack (one bounded state component) and 31 rows.
  good(*g);
  g->x_lo(0) = -1;
  g->x_lo(1) = -1;  // two slacks
  LONGS_EQUAL(kInvalid, build_status(*g));
  good(*g);
  g->du_lo(0) = g->du_lo(1) = -0.1;
  g->x_lo(0) = -1;
  g->x_hi(0) = 1;  // 12 input + 12 rate + 12 soft state + 1 slack rows = 37
  LONGS_EQUAL(kInvalid, build_status(*g));
  good(*g);
  g->x_lo(0) = -1;  // within capacity
  g->du_lo(0) = -0.1;
  LONGS_EQUAL(0, build_status(*g));
}

TEST(MpcErrors, BadMeasurementsAndWeights) {
  good(*g);
  LONGS_EQUAL(0, build_status(*g));
  const double bad_x[3] = {1, kNaN, 0};
  LONGS_EQUAL(kInvalid, static_cast<int>(g->solve(bad_x)));
  CHECK_TRUE(u0_finite(*g));
  DOUBLES_EQUAL(0.0, g->u0()[0], 0.0);
  const double x[3] = {1, 0, 0};
  LONGS_EQUAL(0, static_cast<int>(g->solve(x)));  // recovers
  g->y_ref(2, 0) = kNaN;
  LONGS_EQUAL(kInvalid, static_cast<int>(g->update_references()));
  good(*g);
  g->options().slack_weight = -1;
  LONGS_EQUAL(kInvalid, build_status(*g));
  good(*g);
  g->options().slack_weight = kNaN;
  LONGS_EQUAL(kInvalid, build_status(*g));
}

TEST(MpcErrors, HardStateBoundsThatCannotHoldAreInfeasible) {
  for (mpc::Form form : {mpc::Form::kFactored, mpc::Form::kInputs}) {
    good(*g);
    g->options().form = form;
    g->x_hi(0) = 0.5;  // position <= 0.5, starting at 2 with |u| <= 1: impossible at x_1
    g->options().soft_state_constraints = false;
    LONGS_EQUAL(0, build_status(*g));
    const double x[3] = {2, 0, 0};
    LONGS_EQUAL(static_cast<int>(mpc::Status::kInfeasible), static_cast<int>(g->solve(x)));
    CHECK_TRUE(u0_finite(*g));
    // The same bounds soft: optimal, the slack takes the violation.
    g->options().soft_state_constraints = true;
    LONGS_EQUAL(0, build_status(*g));
    LONGS_EQUAL(0, static_cast<int>(g->solve(x)));
    DOUBLES_EQUAL(-1.0, g->u0()[0], 1e-9);  // pushes back as hard as it can
  }
}

TEST(MpcErrors, IndefiniteStageHessian) {
  good(*g);
  g->R(0, 0) = g->R(1, 1) = 0;
  for (int i = 0; i < 3; ++i) g->B(i, 1) = 0;  // input 1 has no effect and no cost
  LONGS_EQUAL(static_cast<int>(mpc::Status::kNotPositiveDefinite), build_status(*g));
  good(*g);
  g->R(0, 0) = g->R(1, 1) = -5;  // concave in u
  LONGS_EQUAL(static_cast<int>(mpc::Status::kNotPositiveDefinite), build_status(*g));
  // The input form refuses it at build too (the same Riccati check), and a solve after a
  // refused build is a status, with finite outputs.
  g->options().form = mpc::Form::kInputs;
  LONGS_EQUAL(static_cast<int>(mpc::Status::kNotPositiveDefinite), build_status(*g));
  const double x[3] = {1, 0, 0};
  CHECK_TRUE(g->solve(x) != mpc::Status::kOptimal);
  CHECK_TRUE(u0_finite(*g));
}
