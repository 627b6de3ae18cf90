// Unconstrained LTI MPC against independent references: the finite-horizon LQR (Riccati
// recursion in long double, tests/mpc/mpc_test_util.h) and, with every feature of the cost
// (outputs, rate weight, control horizon M < P, affine term, references), the KKT system of the
// multiple-shooting form. Both condensed forms (factored and input), double and float.
#include <cstdio>
#include <memory>
#include <random>

#include "core/mpc/linear_mpc.h"
#include "mpc_test_util.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
using test::MatD;
using test::VecD;
using Size = mpc::MpcSize<6, 3, 6, 12, 0, 0>;
std::unique_ptr<mpc::LinearMpc<double, Size>> g_mpc = std::make_unique<mpc::LinearMpc<double, Size>>();
std::unique_ptr<mpc::LinearMpc<float, Size>> g_mpcf = std::make_unique<mpc::LinearMpc<float, Size>>();

// Inputs of the last solve (nu x P) and the cost predict() reports.
template <typename Mpc>
MatD inputs(Mpc& mpc, int nu, int P, double* cost) {
  using T = typename Mpc::Scalar;
  T u[12 * 3];
  *cost = static_cast<double>(mpc.predict(nullptr, 0, u, 3));
  MatD U(nu, P);
  for (int k = 0; k < P; ++k)
    for (int i = 0; i < nu; ++i) U(i, k) = static_cast<double>(u[k * 3 + i]);
  return U;
}

}  // namespace

TEST_GROUP(MpcLqr){};

TEST(MpcLqr, UnconstrainedEqualsFiniteHorizonRiccati) {
  std::mt19937 g(11);
  std::uniform_int_distribution<int> dx(1, 6), du(1, 3), dp(1, 12);
  std::normal_distribution<double> N(0, 1);
  double worst = 0, worst_cost = 0;
  int cases = 0;
  for (int t = 0; t < 300; ++t) {
    test::RandomLtiOptions o;
    o.nx = dx(g);
    o.nu = du(g);
    o.P = dp(g);
    const test::LtiData d = test::random_lti(g, o);
    VecD x0(d.nx);
    for (int i = 0; i < d.nx; ++i) x0(i) = N(g);
    double ref_cost = 0;
    const MatD u_ref = test::riccati_reference(d, x0, &ref_cost);
    const double scale = 1.0 + u_ref.cwiseAbs().maxCoeff();
    for (mpc::Form form : {mpc::Form::kFactored, mpc::Form::kInputs}) {
      CHECK_TRUE(test::load(d, *g_mpc));
      g_mpc->options().form = form;
      LONGS_EQUAL(0, static_cast<int>(g_mpc->build()));
      double x[6];
      for (int i = 0; i < d.nx; ++i) x[i] = x0(i);
      LONGS_EQUAL(0, static_cast<int>(g_mpc->solve(x)));
      double cost = 0;
      const MatD u = inputs(*g_mpc, d.nu, d.P, &cost);
      const double err = test::max_abs_diff(u, u_ref) / scale;
      const double cerr = std::fabs(cost - ref_cost) / (1.0 + std::fabs(ref_cost));
      worst = std::max(worst, err);
      worst_cost = std::max(worst_cost, cerr);
      for (int i = 0; i < d.nu; ++i) DOUBLES_EQUAL(u_ref(i, 0), g_mpc->u0()[i], 1e-9 * scale);
      ++cases;
    }
  }
  std::printf("\n  LQR: worst input error %.2e, cost error %.2e (relative) over %d solves\n", worst, worst_cost, cases);
  CHECK_TRUE(worst <= 1e-9);
  CHECK_TRUE(worst_cost <= 1e-9);
  LONGS_EQUAL(600, cases);
}

TEST(MpcLqr, EveryCostFeatureEqualsMultipleShootingKkt) {
  std::mt19937 g(12);
  std::uniform_int_distribution<int> dx(1, 6), du(1, 3), dp(1, 12);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N(0, 1);
  double worst = 0;
  for (int t = 0; t < 300; ++t) {
    test::RandomLtiOptions o;
    o.nx = dx(g);
    o.nu = du(g);
    o.P = dp(g);
    o.M = 1 + static_cast<int>(U(g) * o.P);
    o.outputs = U(g) < 0.5;
    o.ny = 1 + static_cast<int>(U(g) * 5);
    o.rate_weight = U(g) < 0.6;
    o.affine = U(g) < 0.5;
    o.references = U(g) < 0.6;
    const test::LtiData d = test::random_lti(g, o);
    VecD x0(d.nx), up(d.nu);
    for (int i = 0; i < d.nx; ++i) x0(i) = N(g);
    for (int i = 0; i < d.nu; ++i) up(i) = N(g);
    double ref_cost = 0;
    const MatD u_ref = test::kkt_unconstrained(d, x0, up, &ref_cost);
    const double scale = 1.0 + u_ref.cwiseAbs().maxCoeff();
    for (mpc::Form form : {mpc::Form::kFactored, mpc::Form::kInputs}) {
      CHECK_TRUE(test::load(d, *g_mpc));
      g_mpc->options().form = form;
      LONGS_EQUAL(0, static_cast<int>(g_mpc->build()));
      double x[6], u_prev[3];
      for (int i = 0; i < d.nx; ++i) x[i] = x0(i);
      for (int i = 0; i < d.nu; ++i) u_prev[i] = up(i);
      LONGS_EQUAL(0, static_cast<int>(g_mpc->solve(x, u_prev)));
      double cost = 0;
      const MatD u = inputs(*g_mpc, d.nu, d.P, &cost);
      worst = std::max(worst, test::max_abs_diff(u, u_ref) / scale);
      DOUBLES_EQUAL(ref_cost, cost, 1e-8 * (1.0 + std::fabs(ref_cost)));
    }
  }
  std::printf("\n  every feature: worst input error %.2e (relative)\n", worst);
  CHECK_TRUE(worst <= 1e-9);
}

// Float: the factored form keeps the error at float's rounding level times the (small)
// condition of the closed loop; checked against the long-double Riccati at 1e-4 relative.
TEST(MpcLqr, FloatFactoredFormMatchesRiccati) {
  std::mt19937 g(13);
  std::uniform_int_distribution<int> dx(1, 6), du(1, 3), dp(1, 12);
  std::normal_distribution<double> N(0, 1);
  double worst = 0;
  for (int t = 0; t < 200; ++t) {
    test::RandomLtiOptions o;
    o.nx = dx(g);
    o.nu = du(g);
    o.P = dp(g);
    o.radius = 0.95;
    const test::LtiData d = test::random_lti(g, o);
    VecD x0(d.nx);
    for (int i = 0; i < d.nx; ++i) x0(i) = N(g);
    const MatD u_ref = test::riccati_reference(d, x0, nullptr);
    CHECK_TRUE(test::load(d, *g_mpcf));
    LONGS_EQUAL(0, static_cast<int>(g_mpcf->build()));
    float x[6];
    for (int i = 0; i < d.nx; ++i) x[i] = static_cast<float>(x0(i));
    LONGS_EQUAL(0, static_cast<int>(g_mpcf->solve(x)));
    double cost = 0;
    const MatD u = inputs(*g_mpcf, d.nu, d.P, &cost);
    worst = std::max(worst, test::max_abs_diff(u, u_ref) / (1.0 + u_ref.cwiseAbs().maxCoeff()));
  }
  std::printf("\n  float: worst input error %.2e (relative)\n", worst);
  CHECK_TRUE(worst <= 1e-4);
}
