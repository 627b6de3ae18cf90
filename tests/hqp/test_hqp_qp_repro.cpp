// Minimal reproducer for a core/qp defect met while building the HQP references: on this QP
// (one level of the plain reference cascade of test_hqp_qp_reference: semidefinite P, dependent
// equality rows imposed from higher levels) core/qp returns kOptimal while its own KKT
// certificate has stationarity ~0.47 and complementarity ~0.18. The test states the contract:
// "optimal" must come with a KKT certificate (scaled 1e-6). Data: data/qp_kkt_repro.json.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/qp/qp_solver.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;

TEST_GROUP(QpReproForHqp){};

TEST(QpReproForHqp, OptimalComesWithKktCertificate) {
  std::ifstream f(HQP_TEST_DATA "/qp_kkt_repro.json");
  CHECK_TRUE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  const nlohmann::json doc = nlohmann::json::parse(ss.str(), nullptr, false);
  CHECK_FALSE(doc.is_discarded());
  const int n = static_cast<int>(doc["q"].size());
  const int m = static_cast<int>(doc["l"].size());
  auto prob = std::make_unique<qp::Problem<double, 48, 64>>();
  auto solver = std::make_unique<qp::Solver<double, 48, 64>>();
  CHECK_TRUE(prob->resize(n, m));
  double scale = 1.0;
  for (int i = 0; i < n; ++i) {
    prob->q(i) = doc["q"][i].get<double>();
    scale = std::fmax(scale, std::fabs(prob->q(i)));
    for (int j = 0; j < n; ++j) {
      prob->P(i, j) = doc["P"][i][j].get<double>();
      scale = std::fmax(scale, std::fabs(prob->P(i, j)));
    }
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) prob->A(i, j) = doc["A"][i][j].get<double>();
    prob->l(i) = doc["l"][i].get<double>();
    prob->u(i) = doc["u"][i].get<double>();
  }
  const qp::Status st = solver->solve(*prob);
  const auto r = solver->result();
  std::printf("\n[qp repro] status %s, stationarity %g, complementarity %g, iterations %d\n", qp::to_string(st),
              r.kkt.stationarity, r.kkt.complementarity, r.iterations);
  if (st == qp::Status::kOptimal) {
    CHECK(r.kkt.stationarity <= 1e-6 * scale);
    CHECK(r.kkt.complementarity <= 1e-6 * scale);
  }
}
