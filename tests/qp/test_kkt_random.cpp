// KKT certificate on 2,100 random strictly convex QPs (1,500 double, 600 float) over sizes
// n = 2..40, m up to 2n inequalities + n/3 equalities, with duplicate rows (every 17th row)
// and one- and two-sided bounds. The certificate (kkt_check.h) is computed independently in
// long double from x, y and the data. Stated scaled tolerances:
//   double: every residual <= 1e-9     float: every residual <= 2e-4
// (float: P has condition ~1e2..1e3, so eps_float * cond ~ 1e-4 is what the data allow).
#include <cstdio>

#include "core/qp/qp_solver.h"
#include "kkt_check.h"
#include "random_qp.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {

using hqpctl::qp::Status;
constexpr int kN = 40;
constexpr int kM = 94;  // 2 * 40 + 40 / 3

hqpctl::test::RandomQp<kN, kM> g_gen;
hqpctl::qp::Problem<double, kN, kM> g_pd;
hqpctl::qp::Solver<double, kN, kM> g_sd;
hqpctl::qp::Problem<float, kN, kM> g_pf;
hqpctl::qp::Solver<float, kN, kM> g_sf;

void sizes(int seed, int nmax, int& n, int& mi, int& me) {
  hqpctl::test::Rng r(static_cast<std::uint64_t>(seed) + 777);
  n = 2 + static_cast<int>(r.next() % static_cast<std::uint64_t>(nmax - 1));
  mi = static_cast<int>(r.next() % static_cast<std::uint64_t>(2 * n + 1));
  me = static_cast<int>(r.next() % static_cast<std::uint64_t>(n / 3 + 1));
}

}  // namespace

TEST_GROUP(QpKktRandom){};

TEST(QpKktRandom, Double1500Problems) {
  long double worst = 0;
  int active_total = 0;
  for (int seed = 0; seed < 1500; ++seed) {
    int n, mi, me;
    sizes(seed, kN, n, mi, me);
    g_gen.generate(static_cast<std::uint64_t>(seed), n, mi, me);
    g_gen.write(g_pd, seed % 7);
    g_sd.reset();
    const Status st = g_sd.solve(g_pd);
    if (st != Status::kOptimal) {
      std::printf("seed %d (n=%d mi=%d me=%d): status %s\n", seed, n, mi, me, hqpctl::qp::to_string(st));
    }
    LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(st));
    const auto rep = hqpctl::test::kkt_check(g_pd.view(), g_sd.x(), g_sd.y());
    CHECK_TRUE(rep.finite);
    if (rep.worst() > worst) worst = rep.worst();
    if (rep.worst() > 1e-9L) {
      std::printf("seed %d: st %.3Le pr %.3Le du %.3Le co %.3Le\n", seed, rep.stationarity, rep.primal, rep.dual,
                  rep.complementarity);
    }
    CHECK_TRUE(rep.worst() <= 1e-9L);
    for (int i = 0; i < g_pd.m(); ++i) active_total += g_sd.active_set()[i] != hqpctl::qp::ActiveState::kInactive;
  }
  // The family must exercise the active set, or the certificate is trivial.
  CHECK_TRUE(active_total > 1500 * 3);
  std::printf("\n  double: worst scaled KKT residual %.2Le, %d active rows in total\n", worst, active_total);
}

TEST(QpKktRandom, Float600Problems) {
  long double worst = 0;
  for (int seed = 0; seed < 600; ++seed) {
    int n, mi, me;
    sizes(seed + 100000, 20, n, mi, me);
    g_gen.generate(static_cast<std::uint64_t>(seed) + 100000, n, mi, me);
    g_gen.write(g_pf, 0);
    g_sf.reset();
    const Status st = g_sf.solve(g_pf);
    LONGS_EQUAL(static_cast<int>(Status::kOptimal), static_cast<int>(st));
    const auto rep = hqpctl::test::kkt_check(g_pf.view(), g_sf.x(), g_sf.y());
    CHECK_TRUE(rep.finite);
    if (rep.worst() > worst) worst = rep.worst();
    if (rep.worst() > 2e-4L) {
      std::printf("float seed %d (n=%d mi=%d me=%d): st %.3Le pr %.3Le du %.3Le co %.3Le\n", seed, n, mi, me,
                  rep.stationarity, rep.primal, rep.dual, rep.complementarity);
    }
    CHECK_TRUE(rep.worst() <= 2e-4L);
  }
  std::printf("\n  float: worst scaled KKT residual %.2Le\n", worst);
}
