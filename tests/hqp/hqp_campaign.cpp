#include "hqp_campaign.h"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cmath>

#include "adversarial_hqp.h"
#include "alloc_counter.h"
#include "hqp_certificate.h"
#include "qp_oracle.h"
#include "reference_hqp.h"
#include "solver_fixture.h"

namespace hqpctl::test {

const char* property_name(Property p) {
  switch (p) {
    case Property::kNan:
      return "nan";
    case Property::kHeap:
      return "heap";
    case Property::kInvalid:
      return "invalid";
    case Property::kStatus:
      return "status";
    case Property::kReport:
      return "report";
    case Property::kCertificate:
      return "certificate";
    case Property::kHardRows:
      return "hard_rows";
    case Property::kBruteForce:
      return "brute_force";
    case Property::kPriority:
      return "priority";
  }
  return "?";
}

namespace {

struct CaseCheck {
  bool failed[kNumProperties] = {};
  std::string detail;
  void fail(Property p, const std::string& why) {
    if (!failed[static_cast<int>(p)] && detail.size() < 2000) {
      if (!detail.empty()) detail += "; ";
      detail += std::string(property_name(p)) + ": " + why;
    }
    failed[static_cast<int>(p)] = true;
  }
};

__attribute__((format(printf, 1, 2))) std::string fmt(const char* f, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

// Index of the first level whose status is not kOptimal (num_levels if none).
int first_not_optimal(const BigSolver& s) {
  int f = 0;
  while (f < s.num_levels() && s.level(f).status == hqp::Status::kOptimal) ++f;
  return f;
}

void check_level0_hard_rows(const DenseStack& d, const Eigen::VectorXd& x, const BigSolver& s, CaseCheck& cc) {
  const DenseLevel& L = d.levels[0];
  for (int i = 0; i < L.C.rows(); ++i) {
    const double g = L.C.row(i).dot(x);
    const double size = L.C.row(i).cwiseAbs().dot(x.cwiseAbs());
    double v = 0.0, bound = 0.0;
    if (L.hi(i) < 1e20 && g > L.hi(i)) v = g - L.hi(i), bound = L.hi(i);
    if (L.lo(i) > -1e20 && g < L.lo(i)) v = L.lo(i) - g, bound = L.lo(i);
    if (v > 1e-7 * (1.0 + std::fabs(bound) + size)) {
      cc.fail(Property::kHardRows, fmt("level 1 row %d violated by %.3g (bound %.6g)", i, v, bound));
      return;
    }
  }
  double scale = 0.0;
  for (int i = 0; i < L.A.rows(); ++i) {
    const double t = L.A.row(i).cwiseAbs().dot(x.cwiseAbs()) + std::fabs(L.b(i));
    scale += L.we(i) * t * t;
  }
  if (s.level(0).eq_residual_sq > 1e-16 * scale + 1e-300)
    cc.fail(Property::kHardRows, fmt("level 1 |v|^2 %.3g (scale %.3g)", s.level(0).eq_residual_sq, scale));
}

// Constructed with the program (its buffers are allocated once, before any test runs: a test
// harness counting leaks per test must not see them). It only keeps a reference to the
// solver's backend, so the order of static initialisation does not matter.
QpOracle g_oracle(big_solver().own_qp_backend(), BigSolver::QpSolverType::kMaxVariables,
                  BigSolver::QpSolverType::kMaxRows);

QpOracle& oracle() { return g_oracle; }

// Fault-injected cases: a share of the seeds, decided from the seed alone.
bool fault_case(std::uint64_t seed, double share) {
  return static_cast<double>((seed * 0xD1B54A32D192ED03ull) >> 11) * 0x1.0p-53 < share;
}

// Sum over level p's rows of weight * (|a||x| + |b|)^2: the size of the terms of |v|^2 + |w|^2.
double level_term_size(const DenseStack& d, const Eigen::VectorXd& x, int p) {
  const DenseLevel& L = d.levels[static_cast<size_t>(p)];
  double s = 0.0;
  for (int i = 0; i < L.A.rows(); ++i) {
    const double t = L.A.row(i).cwiseAbs().dot(x.cwiseAbs()) + std::fabs(L.b(i));
    s += L.we(i) * t * t;
  }
  for (int i = 0; i < L.C.rows(); ++i) {
    double b = 0.0;
    if (L.hi(i) < 1e20) b = std::fabs(L.hi(i));
    if (L.lo(i) > -1e20) b = std::max(b, std::fabs(L.lo(i)));
    const double t = L.C.row(i).cwiseAbs().dot(x.cwiseAbs()) + b;
    s += L.wi(i) * t * t;
  }
  return s;
}

// Solves d cut to its first `keep` levels with the campaign's solver and compares the levels of
// both optimal prefixes with the full solve's (v2, w2 given, x_full its point).
void check_priority(const DenseStack& d, int keep, const std::vector<double>& v2, const std::vector<double>& w2,
                    const std::vector<hqp::Status>& status, const Eigen::VectorXd& x_full, CaseCheck& cc) {
  DenseStack cut = d;
  cut.levels.resize(static_cast<size_t>(keep));
  BigSolver& s = big_solver();
  if (!to_stack(cut, big_stack())) return;
  s.solve(big_stack());
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(s.x(), d.n);
  for (int p = 0; p < keep; ++p) {
    if (status[static_cast<size_t>(p)] != hqp::Status::kOptimal || s.level(p).status != hqp::Status::kOptimal) return;
    const double size = std::max(level_term_size(d, x, p), level_term_size(d, x_full, p));
    const double a = s.level(p).eq_residual_sq, b = s.level(p).ineq_violation_sq;
    const double dv = std::fabs(v2[static_cast<size_t>(p)] - a), dw = std::fabs(w2[static_cast<size_t>(p)] - b);
    if (dv > 1e-6 * (1.0 + a + b) + 1e-9 * size || dw > 1e-6 * (1.0 + a + b) + 1e-9 * size) {
      cc.fail(Property::kPriority,
              fmt("level %d: with the lower levels v2 %.10g w2 %.10g, cut to %d levels v2 %.10g w2 %.10g", p + 1,
                  v2[static_cast<size_t>(p)], w2[static_cast<size_t>(p)], keep, a, b));
      return;
    }
  }
}

void check_case(const AdversarialCase& c, const CampaignOptions& opt, CampaignStats& st, CaseCheck& cc, long index,
                bool with_priority = true) {
  BigSolver& s = big_solver();
  QpOracle& orc = oracle();
  s.set_qp_backend(&orc);
  const bool faults = fault_case(c.seed, opt.fault_case_share);
  orc.set_faults(faults ? opt.fault_rate : 0.0, c.seed);
  if (faults) ++st.fault_cases;
  const long faults0 = orc.faults, solves0 = orc.solves;
  orc.begin_solve();
  s.options() = hqp::Options{};
  s.options().max_qp_iterations = c.max_qp_iterations;
  s.options().warm_start = c.warm_start;
  s.options().slack_regularization = c.slack_regularization;
  s.forget_warm_start();
  for (const DenseStack& pre : c.prelude) {
    if (!to_stack(pre, big_stack())) continue;
    s.solve(big_stack());
    ++st.solves;
  }
  const DenseStack& d = c.stack;
  if (!to_stack(d, big_stack())) {
    cc.fail(Property::kInvalid, "case does not fit the test stack");
    return;
  }
  AllocationCounter heap;
  const hqp::Status status = s.solve(big_stack());
  const long allocations = static_cast<long>(heap.allocations());
  ++st.solves;
  st.stack_status[std::min(7, std::max(0, static_cast<int>(status)))]++;
  if (allocations != 0) cc.fail(Property::kHeap, fmt("%ld allocations", allocations));

  st.faults += orc.faults - faults0;
  st.qp_solves += orc.solves - solves0;
  if (orc.finding()) {
    ++st.qp_findings;
    if (st.finding_seeds.size() < 50) st.finding_seeds.push_back(c.seed);
    if (!opt.findings_dir.empty()) {
      const std::string path = opt.findings_dir + "/qp_seed_" + std::to_string(c.seed) + ".json";
      if (std::FILE* f = std::fopen(path.c_str(), "w")) {
        std::fprintf(f, "%s", orc.finding_json().c_str());
        std::fclose(f);
      }
    }
    if (st.qp_findings <= opt.print_failures)
      std::printf("QP finding, seed %llu: %s\n", static_cast<unsigned long long>(c.seed), orc.finding_what());
  }
  const int nl = static_cast<int>(d.levels.size());
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(s.x(), d.n);
  bool finite = x.allFinite();
  for (int p = 0; p < s.num_levels(); ++p)
    finite = finite && std::isfinite(s.level(p).eq_residual_sq) && std::isfinite(s.level(p).ineq_violation_sq);
  if (!finite) cc.fail(Property::kNan, "non-finite x or residual");

  if (c.expect_invalid) {
    ++st.invalid_cases;
    if (status != hqp::Status::kInvalidInput)
      cc.fail(Property::kInvalid, std::string("planted invalid input, status ") + hqp::to_string(status));
    if (x.size() > 0 && x.cwiseAbs().maxCoeff() != 0.0) cc.fail(Property::kInvalid, "x != 0");
    for (int p = 0; p < nl; ++p)
      if (s.level(p).status != hqp::Status::kInvalidInput) cc.fail(Property::kInvalid, "level not flagged");
    return;
  }
  if (status == hqp::Status::kInvalidInput) {
    cc.fail(Property::kInvalid, "valid input reported invalid");
    return;
  }
  if (!finite) return;
  if (s.num_levels() != nl) cc.fail(Property::kStatus, "num_levels differs");

  // status consistency
  const int f = first_not_optimal(s);
  if (status == hqp::Status::kOptimal && f < nl)
    cc.fail(Property::kStatus, fmt("stack optimal, level %d is not", f + 1));
  if (status != hqp::Status::kOptimal) {
    ++st.not_optimal_cases;
    if (f == nl)
      cc.fail(Property::kStatus, std::string("stack ") + hqp::to_string(status) + ", every level optimal");
    else if (s.level(f).status != status)
      cc.fail(Property::kStatus, std::string("stack ") + hqp::to_string(status) + ", first bad level " +
                                     hqp::to_string(s.level(f).status));
  }

  // reported residuals
  std::vector<double> v2, w2, err;
  long_double_residuals(d, x, v2, w2, err);
  for (int p = 0; p < nl; ++p) {
    const double dv = std::fabs(s.level(p).eq_residual_sq - v2[p]);
    const double dw = std::fabs(s.level(p).ineq_violation_sq - w2[p]);
    if (dv > err[p] + 1e-300 || dw > err[p] + 1e-300)
      cc.fail(Property::kReport, fmt("level %d: |dv2| %.3g |dw2| %.3g", p + 1, dv, dw) + fmt(" (bound %.3g)", err[p]));
  }

  // certificates of every level reported optimal
  for (int p = 0; p < nl; ++p) {
    if (s.level(p).status != hqp::Status::kOptimal) continue;
    const LevelCertificate cert = certify_level(d, x, p);
    ++st.certified_levels;
    const bool outside = c.scaled || c.near_dependent;
    if (outside) {
      st.worst_outside_stationarity = std::max(st.worst_outside_stationarity, cert.stationarity);
    } else if (cert.stationarity > st.worst_stationarity) {
      st.worst_stationarity = cert.stationarity;
      st.worst_stationarity_seed = c.seed;
    }
    if (!(cert.stationarity <= opt.stationarity_tol))
      cc.fail(Property::kCertificate,
              fmt("level %d: stationarity %.3g (%d active)", p + 1, cert.stationarity, cert.active) +
                  std::string(" path ") + hqp::to_string(s.level(p).path));
  }

  if (c.level0_feasible && nl > 0 && s.level(0).status == hqp::Status::kOptimal) {
    ++st.level0_hard_checked;
    check_level0_hard_rows(d, x, s, cc);
  }

  if (c.well_posed && opt.brute_force_every > 0 && index % opt.brute_force_every == 0) {
    const ReferenceResult ref = brute_force_hqp(d);
    if (ref.ok) {
      ++st.brute_force_cases;
      for (int p = 0; p < f; ++p) {
        // a level with no freedom left (skipped) is x of the levels above evaluated in its
        // rows: already compared there, and as conditioned as they are
        if (s.level(p).path == hqp::LevelPath::kSkipped) continue;
        // the split of a level's optimum between |v|^2 and |w|^2 is only as accurate as the
        // level's total: both are compared relative to 1 + |v|^2 + |w|^2
        const double tot = 1.0 + std::fabs(ref.v2[p]) + std::fabs(ref.w2[p]);
        const double dv = std::fabs(s.level(p).eq_residual_sq - ref.v2[p]) / tot;
        const double dw = std::fabs(s.level(p).ineq_violation_sq - ref.w2[p]) / tot;
        st.worst_brute_force = std::max(st.worst_brute_force, std::max(dv, dw));
        // plus 1e-9 of the level's term sizes at x: a level evaluated at an x that its higher
        // levels fix through rows 1e3 larger inherits their rounding
        const double allow = 1e-6 + 1e-9 * level_term_size(d, x, p) / tot;
        if (dv > allow || dw > allow)
          cc.fail(Property::kBruteForce,
                  fmt("level %d: v2 %.10g (ref %.10g)", p + 1, s.level(p).eq_residual_sq, ref.v2[p]) +
                      fmt(" w2 %.10g (ref %.10g)", s.level(p).ineq_violation_sq, ref.w2[p]));
      }
    }
  }
  // priority: cut stacks (after everything else: it re-solves with the same solver)
  if (nl >= 2 && with_priority && !c.near_dependent && !c.scaled) {
    ++st.priority_cases;
    std::vector<double> rv2(static_cast<size_t>(nl)), rw2(static_cast<size_t>(nl));
    std::vector<hqp::Status> rst(static_cast<size_t>(nl));
    for (int p = 0; p < nl; ++p) {
      rv2[static_cast<size_t>(p)] = s.level(p).eq_residual_sq;
      rw2[static_cast<size_t>(p)] = s.level(p).ineq_violation_sq;
      rst[static_cast<size_t>(p)] = s.level(p).status;
    }
    CaseCheck pc;
    check_priority(d, 1, rv2, rw2, rst, x, pc);
    if (!pc.failed[static_cast<int>(Property::kPriority)] && nl >= 3) check_priority(d, nl - 1, rv2, rw2, rst, x, pc);
    if (pc.failed[static_cast<int>(Property::kPriority)]) cc.fail(Property::kPriority, pc.detail.substr(10));
  }
}

}  // namespace

CampaignStats run_campaign(const CampaignOptions& opt) {
  CampaignStats st;
  const auto t0 = std::chrono::steady_clock::now();
  int printed = 0;
  for (long i = 0; i < opt.cases; ++i) {
    const std::uint64_t seed = opt.seed + static_cast<std::uint64_t>(i);
    const AdversarialCase c = make_case(seed);
    ++st.cases;
    if (c.quadruped) ++st.quadruped_cases;
    if (c.max_qp_iterations > 0) ++st.capped_cases;
    if (!c.prelude.empty()) ++st.warm_garbage_cases;
    CaseCheck cc;
    check_case(c, opt, st, cc, i);
    const bool outside = c.scaled || c.near_dependent;
    if (outside) ++st.outside_cases;
    bool any = false;
    for (int k = 0; k < kNumProperties; ++k) {
      if (!cc.failed[k]) continue;
      ++(outside ? st.failures_outside : st.failures)[k];
      any = true;
    }
    if (any && outside) {
      ++st.failed_cases_outside;
      if (st.failing_seeds_outside.size() < 50) st.failing_seeds_outside.push_back(seed);
      if (printed < opt.print_failures) {
        ++printed;
        std::printf("FAIL (outside the domain) seed %llu [%s] n %d levels %zu cap %d: %s\n",
                    static_cast<unsigned long long>(seed), c.features.c_str(), c.stack.n, c.stack.levels.size(),
                    c.max_qp_iterations, cc.detail.c_str());
      }
    }
    if (any && !outside) {
      ++st.failed_cases;
      if (st.failing_seeds.size() < 50) st.failing_seeds.push_back(seed);
      if (printed < opt.print_failures) {
        ++printed;
        std::printf("FAIL seed %llu [%s] n %d levels %zu cap %d: %s\n", static_cast<unsigned long long>(seed),
                    c.features.c_str(), c.stack.n, c.stack.levels.size(), c.max_qp_iterations, cc.detail.c_str());
      }
    }
    if (opt.progress && (i + 1) % 100000 == 0) {
      std::printf("... %ld cases, %ld failed, %ld failed outside the domain\n", i + 1, st.failed_cases,
                  st.failed_cases_outside);
      std::fflush(stdout);
    }
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

bool write_hqp_file(const DenseStack& d, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  auto num = [&](double v) {
    if (std::isnan(v))
      std::fprintf(f, "NaN");  // not JSON: hqp_solve rejects it (exit 2)
    else if (std::isinf(v))
      std::fprintf(f, "%s1e300", v < 0 ? "-" : "");
    else
      std::fprintf(f, "%.17g", v);
  };
  auto vec = [&](const Eigen::VectorXd& v) {
    std::fprintf(f, "[");
    for (int i = 0; i < v.size(); ++i) {
      if (i) std::fprintf(f, ", ");
      num(v(i));
    }
    std::fprintf(f, "]");
  };
  auto mat = [&](const Eigen::MatrixXd& m) {
    std::fprintf(f, "[");
    for (int i = 0; i < m.rows(); ++i) {
      if (i) std::fprintf(f, ",\n    ");
      vec(m.row(i).transpose());
    }
    std::fprintf(f, "]");
  };
  std::fprintf(f, "{\"nx\": %d,\n \"levels\": [", d.n);
  for (size_t p = 0; p < d.levels.size(); ++p) {
    const DenseLevel& L = d.levels[p];
    std::fprintf(f, "%s\n  {\"A\": ", p ? "," : "");
    mat(L.A);
    std::fprintf(f, ",\n   \"b\": ");
    vec(L.b);
    std::fprintf(f, ",\n   \"C\": ");
    mat(L.C);
    std::fprintf(f, ",\n   \"dl\": ");
    vec(L.lo);
    std::fprintf(f, ",\n   \"d\": ");
    vec(L.hi);
    Eigen::VectorXd w(L.we.size() + L.wi.size());
    w << L.we, L.wi;
    std::fprintf(f, ",\n   \"weights\": ");
    vec(w);
    std::fprintf(f, "}");
  }
  std::fprintf(f, "\n ]}\n");
  return std::fclose(f) == 0;
}

void explain_case(std::uint64_t seed, std::FILE* out) {
  const AdversarialCase c = make_case(seed);
  std::fprintf(out,
               "case %llu [%s]: n %d, %zu levels, cap %d, warm %d, reg %g, prelude %zu, "
               "invalid %d, level0_feasible %d, well_posed %d\n",
               static_cast<unsigned long long>(seed), c.features.c_str(), c.stack.n, c.stack.levels.size(),
               c.max_qp_iterations, int(c.warm_start), c.slack_regularization, c.prelude.size(), int(c.expect_invalid),
               int(c.level0_feasible), int(c.well_posed));
  const DenseStack& d = c.stack;
  std::fprintf(out, "fault-injected: %d\n", int(fault_case(seed, CampaignOptions{}.fault_case_share)));
  for (size_t p = 0; p < d.levels.size() && d.n <= 12; ++p) {
    const DenseLevel& L = d.levels[p];
    for (int i = 0; i < L.A.rows(); ++i) {
      std::fprintf(out, "  L%zu eq  [", p + 1);
      for (int j = 0; j < d.n; ++j) std::fprintf(out, " %.6g", L.A(i, j));
      std::fprintf(out, " ] = %.9g (w %.3g)\n", L.b(i), L.we(i));
    }
    for (int i = 0; i < L.C.rows(); ++i) {
      std::fprintf(out, "  L%zu in  %.9g <= [", p + 1, L.lo(i));
      for (int j = 0; j < d.n; ++j) std::fprintf(out, " %.6g", L.C(i, j));
      std::fprintf(out, " ] <= %.9g (w %.3g)\n", L.hi(i), L.wi(i));
    }
  }
  CampaignOptions opt;  // the campaign's defaults: the same faults, if any, as in the campaign
  CampaignStats st;
  CaseCheck cc;
  check_case(c, opt, st, cc, 0);  // every property, for the verdict
  CaseCheck again;
  oracle().trace = out;
  check_case(c, opt, st, again, 0, false);  // the case's own solve, shown below
  oracle().trace = nullptr;
  const BigSolver& s = big_solver();
  std::fprintf(out, "status %s; %s\n", hqp::to_string(s.status()), cc.detail.c_str());
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(s.x(), d.n);
  for (int p = 0; p < s.num_levels(); ++p) {
    const hqp::LevelResult<double>& L = s.level(p);
    const LevelCertificate cert = certify_level(d, x, p);
    std::fprintf(out,
                 "  level %d: %s path %s qp %s iters %d rank %d%s fixed %d polished %d null %d | "
                 "v2 %.10g w2 %.10g | certificate %.3g (%d eq, %d active)\n",
                 p + 1, hqp::to_string(L.status), hqp::to_string(L.path), qp::to_string(L.qp_status), L.iterations,
                 L.rank, L.rank_deficient ? " (deficient)" : "", L.fixed_rows, int(L.polished), L.nullspace_dim,
                 L.eq_residual_sq, L.ineq_violation_sq, cert.stationarity, cert.equalities, cert.active);
  }
  if (d.n <= 12) {
    std::fprintf(out, "  x:");
    for (int j = 0; j < d.n; ++j) std::fprintf(out, " %.12g", x(j));
    std::fprintf(out, "\n");
  }
  if (d.n <= 6 && d.total_in() <= 8 && !c.expect_invalid) {
    const ReferenceResult ref = brute_force_hqp(d);
    if (ref.ok) {
      for (size_t p = 0; p < ref.v2.size(); ++p)
        std::fprintf(out, "  brute force level %zu: v2 %.10g w2 %.10g\n", p + 1, ref.v2[p], ref.w2[p]);
    }
  }
}

void print_campaign(const CampaignStats& s, std::FILE* out) {
  std::fprintf(out,
               "hqp campaign: %ld cases (%ld solves) in %.1f s: %ld failed in the documented "
               "domain; %ld of %ld cases outside it (scaled, near-dependent) failed\n",
               s.cases, s.solves, s.seconds, s.failed_cases, s.failed_cases_outside, s.outside_cases);
  std::fprintf(out, "  failures by property (domain / outside):");
  for (int k = 0; k < kNumProperties; ++k)
    std::fprintf(out, " %s %ld/%ld", property_name(static_cast<Property>(k)), s.failures[k], s.failures_outside[k]);
  std::fprintf(out,
               "\n  cases: invalid %ld, quadruped %ld, iteration cap %ld, warm-start garbage %ld, "
               "not optimal %ld\n",
               s.invalid_cases, s.quadruped_cases, s.capped_cases, s.warm_garbage_cases, s.not_optimal_cases);
  std::fprintf(out, "  QP calls %ld, falsified answers %ld in %ld fault-injected cases, core/qp findings %ld\n",
               s.qp_solves, s.faults, s.fault_cases, s.qp_findings);
  std::fprintf(out, "  stack status:");
  for (int k = 0; k < 8; ++k)
    if (s.stack_status[k] > 0)
      std::fprintf(out, " %s %ld", hqp::to_string(static_cast<hqp::Status>(k)), s.stack_status[k]);
  std::fprintf(out,
               "\n  certified levels %ld (worst stationarity %.3g, seed %llu; outside the domain "
               "%.3g), level-1 hard rows checked %ld, brute-force cases %ld (worst %.3g)\n",
               s.certified_levels, s.worst_stationarity, static_cast<unsigned long long>(s.worst_stationarity_seed),
               s.worst_outside_stationarity, s.level0_hard_checked, s.brute_force_cases, s.worst_brute_force);
  std::fprintf(out, "  priority (cut stack) cases %ld\n", s.priority_cases);
  if (!s.finding_seeds.empty()) {
    std::fprintf(out, "  seeds with core/qp findings:");
    for (std::uint64_t seed : s.finding_seeds) std::fprintf(out, " %llu", static_cast<unsigned long long>(seed));
    std::fprintf(out, "\n");
  }
  if (!s.failing_seeds_outside.empty()) {
    std::fprintf(out, "  failing seeds outside the domain:");
    for (std::uint64_t seed : s.failing_seeds_outside)
      std::fprintf(out, " %llu", static_cast<unsigned long long>(seed));
    std::fprintf(out, "\n");
  }
  if (!s.failing_seeds.empty()) {
    std::fprintf(out, "  failing seeds:");
    for (std::uint64_t seed : s.failing_seeds) std::fprintf(out, " %llu", static_cast<unsigned long long>(seed));
    std::fprintf(out, "\n");
  }
}

}  // namespace hqpctl::test
