// All 29 bundled Maros-Meszaros problems (tests/data/maros_meszaros): the objective must be
// within 1e-6 relative of the published value (absolute 1e-6 where |published| < 1e-5:
// HS51, HS268, S268, TAME; solvers reach ~1e-11 on HS268/S268, below the 5.7e-7 published).
// Also: status optimal, scaled KKT residuals (kkt_check.h) below 1e-6, no NaN.
// MarosMeszarosScaled: the same 29 after an equivalent transformation that a solver must not
// notice (unseen problems come with other scalings): rows scaled by 10^U(-2,2) (l, u alike),
// variables x = S x~ with S = 10^U(-1.5,1.5) (P -> SPS, q -> Sq, A -> AS), and the objective by
// 1e-3 or 1e3 (alternating); the published objective scales with the objective factor.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/qp/qp_solver.h"
#include "kkt_check.h"
#include "mm_json.h"
#include "random_qp.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {

constexpr int kN = 112;   // largest: DUAL3, n = 111
constexpr int kM = 1024;  // largest: KSIP, m = 1021
hqpctl::qp::Problem<double, kN, kM> g_p;
hqpctl::qp::Solver<double, kN, kM> g_s;

void run_problem(const char* name, bool scaled = false) {
  const hqpctl::test::MmFile mm = hqpctl::test::load_mm(HQPCTL_MM_DIR, name, g_p);
  CHECK_TRUE_TEXT(mm.ok, name);
  const int n = g_p.n();
  const int m = g_p.m();
  double r0 = mm.r;
  double ref = mm.reference;
  double c = 1.0;
  if (scaled) {
    std::uint64_t seed = 0;
    for (const char* k = name; *k; ++k) seed = seed * 131 + static_cast<unsigned char>(*k);
    hqpctl::test::Rng g(seed);
    c = (seed % 2) ? 1e-3 : 1e3;
    static double cs[kN];
    for (int j = 0; j < n; ++j) cs[j] = std::pow(10.0, 1.5 * g.uniform());
    for (int i = 0; i < n; ++i) {
      g_p.q(i) *= c * cs[i];
      for (int j = 0; j < n; ++j) g_p.P(i, j) *= c * cs[i] * cs[j];
    }
    for (int r = 0; r < m; ++r) {
      const double rs = std::pow(10.0, 2.0 * g.uniform());
      for (int j = 0; j < n; ++j) g_p.A(r, j) *= rs * cs[j];
      if (g_p.l(r) > -hqpctl::qp::kInfinity) g_p.l(r) *= rs;
      if (g_p.u(r) < hqpctl::qp::kInfinity) g_p.u(r) *= rs;
    }
    r0 *= c;
  }
  g_s.reset();
  const auto st = g_s.solve(g_p);
  const double obj = g_s.objective() + r0;
  const auto rep = hqpctl::test::kkt_check(g_p.view(), g_s.x(), g_s.y());
  const auto& kr = g_s.result().kkt;
  std::printf("\n  %-9s %s obj %.10g ref %.10g iters %d prox %d kkt %.1Le rel st %.1e pr %.1e co %.1e", name,
              hqpctl::qp::to_string(st), obj, c * ref, g_s.iterations(), g_s.result().prox_iterations, rep.worst(),
              static_cast<double>(kr.rel_stationarity), static_cast<double>(kr.rel_primal),
              static_cast<double>(kr.rel_complementarity));
  LONGS_EQUAL(static_cast<int>(hqpctl::qp::Status::kOptimal), static_cast<int>(st));
  CHECK_TRUE(rep.finite);
  const double tol = std::fabs(ref) < 1e-5 ? 1e-6 : 1e-6 * std::fabs(ref);
  DOUBLES_EQUAL(c * ref, obj, c * tol);
  CHECK_TRUE(rep.worst() < 1e-6L);
}

}  // namespace

TEST_GROUP(MarosMeszaros){};

TEST_GROUP(MarosMeszarosScaled){};

#define MM_TEST(NAME)                               \
  TEST(MarosMeszaros, NAME) { run_problem(#NAME); } \
  TEST(MarosMeszarosScaled, NAME) { run_problem(#NAME, true); }

MM_TEST(CVXQP1_S)
MM_TEST(DUAL1)
MM_TEST(DUAL2)
MM_TEST(DUAL3)
MM_TEST(DUAL4)
MM_TEST(DUALC1)
MM_TEST(DUALC2)
MM_TEST(DUALC5)
MM_TEST(DUALC8)
MM_TEST(GENHS28)
MM_TEST(HS118)
MM_TEST(HS21)
MM_TEST(HS268)
MM_TEST(HS35)
MM_TEST(HS35MOD)
MM_TEST(HS51)
MM_TEST(HS52)
MM_TEST(HS53)
MM_TEST(HS76)
MM_TEST(KSIP)
MM_TEST(LOTSCHD)
MM_TEST(QADLITTL)
MM_TEST(QAFIRO)
MM_TEST(QPCBLEND)
MM_TEST(QPTEST)
MM_TEST(QSHARE2B)
MM_TEST(S268)
MM_TEST(TAME)
MM_TEST(ZECEVIC2)
