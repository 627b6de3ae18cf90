// hqp_campaign: the adversarial campaign of core/hqp (hqp_campaign.h) as a program, for long
// runs. Usage: hqp_campaign [--cases N] [--seed S] [--brute-every K] [--print N] [--progress]
//                      [--faults SHARE] [--findings DIR]
//        hqp_campaign --explain SEED     (one case: stack, per-level results, certificates)
//        hqp_campaign --write SEED FILE  (the case's stack as an hqp_solve HQP file)
//        hqp_campaign --check-qp FILE... (QP files, e.g. data/qp_findings: cold core/qp solve,
//                                         the oracle's independent certificate, one line each)
// Exit code 0 when no case failed, 1 otherwise, 2 on a bad command line.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/qp/qp_solver.h"
#include "kkt_check.h"

#include "adversarial_hqp.h"
#include "hqp_campaign.h"

namespace {

// One line per QP file: core/qp's status, tests/qp/kkt_check.h's scaled residuals, and the
// largest primal violation relative to core/qp's documented tolerance (1e3 primal_tol (1 +
// |bound|) + 16 eps |a||x|), as qp_oracle.h judges an "optimal".
int check_qp_files(int argc, char** argv, int first) {
  using namespace hqpctl;
  auto prob = std::make_unique<qp::Problem<double, 128, 128>>();
  auto solver = std::make_unique<qp::Solver<double, 128, 128>>();
  for (int a = first; a < argc; ++a) {
    std::ifstream f(argv[a]);
    std::stringstream ss;
    ss << f.rdbuf();
    const nlohmann::json doc = nlohmann::json::parse(ss.str(), nullptr, false);
    if (doc.is_discarded()) {
      std::fprintf(stderr, "%s: not JSON\n", argv[a]);
      return 2;
    }
    const int n = static_cast<int>(doc["q"].size()), m = static_cast<int>(doc["l"].size());
    if (!prob->resize(n, m)) return 2;
    for (int i = 0; i < n; ++i) {
      prob->q(i) = doc["q"][static_cast<size_t>(i)].get<double>();
      for (int j = 0; j < n; ++j)
        prob->P(i, j) = doc["P"][static_cast<size_t>(i)][static_cast<size_t>(j)].get<double>();
    }
    for (int k = 0; k < m; ++k) {
      prob->l(k) = doc["l"][static_cast<size_t>(k)].get<double>();
      prob->u(k) = doc["u"][static_cast<size_t>(k)].get<double>();
      for (int j = 0; j < n; ++j)
        prob->A(k, j) = doc["A"][static_cast<size_t>(k)][static_cast<size_t>(j)].get<double>();
    }
    solver->reset();
    const qp::Status st = solver->solve(*prob);
    const test::KktReport rep = test::kkt_check(prob->view(), solver->x(), solver->y());
    long double worst = 0.0L;
    for (int k = 0; k < m; ++k) {
      long double s = 0.0L, mag = 0.0L;
      for (int j = 0; j < n; ++j) {
        const long double t = static_cast<long double>(prob->A(k, j)) * solver->x()[j];
        s += t;
        mag += std::fabs(t);
      }
      long double v = 0.0L, b = 0.0L;
      if (prob->u(k) < qp::kInfinity && s > prob->u(k)) v = s - prob->u(k), b = prob->u(k);
      if (prob->l(k) > -qp::kInfinity && s < prob->l(k)) v = prob->l(k) - s, b = prob->l(k);
      const long double lim = 1e3L * solver->options().primal_tol * (1.0L + std::fabs(b)) + 16.0L * 2.220446e-16L * mag;
      if (v > lim) worst = std::max(worst, v / lim);
    }
    std::printf(
        "%s: n %d m %d %s, steps %d prox %d | scaled stationarity %.2Le complementarity %.2Le "
        "dual %.2Le | primal / tolerance %.3Lg\n",
        argv[a], n, m, qp::to_string(st), solver->iterations(), solver->result().prox_iterations, rep.stationarity,
        rep.complementarity, rep.dual, worst);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && !std::strcmp(argv[1], "--check-qp")) return check_qp_files(argc, argv, 2);
  hqpctl::test::CampaignOptions opt;
  opt.cases = 1000000;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (!std::strcmp(argv[i], "--cases") && more)
      opt.cases = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && more)
      opt.seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--brute-every") && more)
      opt.brute_force_every = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--print") && more)
      opt.print_failures = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--progress"))
      opt.progress = true;
    else if (!std::strcmp(argv[i], "--faults") && more)
      opt.fault_case_share = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--findings") && more)
      opt.findings_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--explain") && more) {
      hqpctl::test::explain_case(std::strtoull(argv[++i], nullptr, 10), stdout);
      return 0;
    } else if (!std::strcmp(argv[i], "--write") && i + 2 < argc) {
      const std::uint64_t seed = std::strtoull(argv[i + 1], nullptr, 10);
      const bool ok = hqpctl::test::write_hqp_file(hqpctl::test::make_case(seed).stack, argv[i + 2]);
      return ok ? 0 : 1;
    } else {
      std::fprintf(stderr,
                   "usage: hqp_campaign [--cases N] [--seed S] [--brute-every K] [--print N] [--progress] [--faults "
                   "SHARE] [--findings DIR] | --explain SEED | --write SEED FILE | --check-qp FILE...\n");
      return 2;
    }
  }
  const hqpctl::test::CampaignStats s = hqpctl::test::run_campaign(opt);
  hqpctl::test::print_campaign(s, stdout);
  return s.failed_cases == 0 ? 0 : 1;
}
