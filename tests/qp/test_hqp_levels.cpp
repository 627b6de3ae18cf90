// Two level QPs met by core/hqp's reference cascade (dumped by its HQP_REF_DUMP hook, stored in
// tests/qp/data): semidefinite P with dependent equality rows from higher levels.
//  - hqp_level_almost_lp_column: one column with tiny but nonzero curvature and a large
//    gradient; the Jacobi-scaled proximal weights once returned "optimal" with multipliers of
//    1e13 (stationarity 1e14).
//  - hqp_level_ill_conditioned: weakly curved columns coupled to strongly curved ones; the
//    Jacobi weights once gave a stationarity residual of 1.6e-4 (|P| ~ 3e3).
// Contract (core/hqp's): "optimal" comes with stationarity and complementarity <= 1e-8 (1 +
// |q|_max + |P|_max), checked here with the independent certificate of kkt_check.h too.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/qp/qp_solver.h"
#include "kkt_check.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {
hqpctl::qp::Problem<double, 48, 64> g_p;
hqpctl::qp::Solver<double, 48, 64> g_s;

void run_level(const char* file) {
  std::ifstream f(std::string(HQPCTL_QP_DATA) + "/" + file);
  CHECK_TRUE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  const nlohmann::json doc = nlohmann::json::parse(ss.str(), nullptr, false);
  CHECK_FALSE(doc.is_discarded());
  const int n = static_cast<int>(doc["q"].size());
  const int m = static_cast<int>(doc["A"].size());
  CHECK_TRUE(g_p.resize(n, m));
  double qn = 0, pn = 0;
  for (int i = 0; i < n; ++i) {
    g_p.q(i) = doc["q"][static_cast<size_t>(i)].get<double>();
    qn = std::fmax(qn, std::fabs(g_p.q(i)));
    for (int j = 0; j < n; ++j) {
      g_p.P(i, j) = doc["P"][static_cast<size_t>(i)][static_cast<size_t>(j)].get<double>();
      pn = std::fmax(pn, std::fabs(g_p.P(i, j)));
    }
  }
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < n; ++j) g_p.A(r, j) = doc["A"][static_cast<size_t>(r)][static_cast<size_t>(j)].get<double>();
    g_p.l(r) = doc["l"][static_cast<size_t>(r)].get<double>();
    g_p.u(r) = doc["u"][static_cast<size_t>(r)].get<double>();
  }
  g_s.reset();
  const auto st = g_s.solve(g_p);
  const auto r = g_s.result();
  const auto rep = hqpctl::test::kkt_check(g_p.view(), g_s.x(), g_s.y());
  std::printf("\n  %s: %s, stationarity %.2e, complementarity %.2e, kkt_check %.2Le, steps %d prox %d", file,
              hqpctl::qp::to_string(st), static_cast<double>(r.kkt.stationarity),
              static_cast<double>(r.kkt.complementarity), rep.worst(), r.iterations, r.prox_iterations);
  LONGS_EQUAL(static_cast<int>(hqpctl::qp::Status::kOptimal), static_cast<int>(st));
  const double lim = 1e-8 * (1.0 + qn + pn);
  CHECK_TRUE(r.kkt.stationarity <= lim);
  CHECK_TRUE(r.kkt.complementarity <= lim);
  CHECK_TRUE(rep.worst() <= 1e-7L);  // componentwise, as in QpSemidefiniteRandom
}
}  // namespace

TEST_GROUP(QpHqpLevels){};

TEST(QpHqpLevels, AlmostLpColumn) { run_level("hqp_level_almost_lp_column.json"); }
TEST(QpHqpLevels, IllConditionedCoupling) { run_level("hqp_level_ill_conditioned.json"); }
