// Runs core/qp and judges its answers (see judge.h). Verdict rules, README "Verdicts".
#include "judge.h"

#include <cmath>
#include <cstdio>

#include "core/qp/qp_solver.h"

namespace hqpctl::qp_adv {

namespace qp = hqpctl::qp;
using SmallSolver = qp::Solver<double, kSmallN, kSmallM>;
using LargeSolver = qp::Solver<double, kLargeN, kLargeM>;

const char* verdict_name(Verdict v) {
  static const char* const names[kVerdictCount] = {"agree",
                                                   "wrong-optimal",
                                                   "false-infeasible",
                                                   "false-unbounded",
                                                   "false-nonconvex",
                                                   "missing-certificate",
                                                   "invalid-certificate",
                                                   "crash-or-NaN",
                                                   "over-iteration-bound",
                                                   "inaccurate",
                                                   "other",
                                                   "no-truth"};
  const int i = static_cast<int>(v);
  return i >= 0 && i < kVerdictCount ? names[i] : "?";
}

Truth resolve_truth(const Case& c, const ProblemRef& p, const Equilibration& eq, std::string* why,
                    std::vector<double>* oracle_y) {
  const Tolerances tol = tolerances(c.n, c.m);
  auto feasible_x0 = [&]() {
    if (c.x0.empty()) return false;
    const LD v = max_relative_violation(p, c.x0.data());
    if (v > tol.feasible_point) *why = "known point violates by " + std::to_string(static_cast<double>(v));
    return v <= tol.feasible_point;
  };
  switch (c.truth) {
    case Truth::kInvalidInput:
      return Truth::kInvalidInput;
    case Truth::kOptimal:
      if (!c.xstar.empty()) {
        const KktMeasures k = kkt_measures(p, eq, c.xstar.data(), c.ystar.data());
        if (const char* f = kkt_failure(k, tol)) {
          *why = std::string("generator's KKT point fails: ") + f;
          return Truth::kUnknown;
        }
      }
      return feasible_x0() ? Truth::kOptimal : Truth::kUnknown;
    case Truth::kInfeasible: {
      const CertificateCheck f = check_farkas(p, eq, c.farkas.data(), tol.certificate);
      if (!f.ok) *why = std::string("generator's Farkas vector fails: ") + f.why;
      return f.ok ? Truth::kInfeasible : Truth::kUnknown;
    }
    case Truth::kUnbounded: {
      const CertificateCheck d = check_unbounded(p, eq, c.direction.data(), tol.certificate);
      if (!d.ok) *why = std::string("generator's direction fails: ") + d.why;
      return d.ok && feasible_x0() ? Truth::kUnbounded : Truth::kUnknown;
    }
    case Truth::kNonconvex: {
      const CertificateCheck d = check_nonconvex(p, eq, c.direction.data(), nullptr, tol.certificate);
      if (!d.ok) *why = std::string("generator's direction fails: ") + d.why;
      return d.ok && feasible_x0() ? Truth::kNonconvex : Truth::kUnknown;
    }
    case Truth::kUnknown: {
      const Feasibility f = decide_feasibility(p, eq);
      if (f.kind == Feasibility::Kind::kFeasible) return Truth::kOptimal;  // P definite here
      if (f.kind == Feasibility::Kind::kInfeasible) {
        *oracle_y = f.y;
        return Truth::kInfeasible;
      }
      *why = "feasibility oracle undecided";
      return Truth::kUnknown;
    }
  }
  return Truth::kUnknown;
}

namespace {

qp::ProblemView<double> view_of(const Case& c) {
  qp::ProblemView<double> v;
  v.n = c.view.n == Case::View::kData ? c.n : c.view.n;
  v.m = c.view.m == Case::View::kData ? c.m : c.view.m;
  v.ldp = c.n;
  v.lda = c.n;
  v.P = c.view.null_P ? nullptr : c.P.data();
  v.q = c.view.null_q ? nullptr : c.q.data();
  v.A = c.view.null_A || c.m == 0 ? nullptr : c.A.data();
  v.l = c.view.null_l ? nullptr : c.l.data();
  v.u = c.view.null_u ? nullptr : c.u.data();
  return v;
}

bool finite_output(const qp::ResultView<double>& r, int n_cap, int m_cap) {
  if (!std::isfinite(r.objective)) return false;
  if (r.n < 0 || r.n > n_cap || r.m < 0 || r.m > m_cap) return false;
  for (int i = 0; r.x && i < r.n; ++i) {
    if (!std::isfinite(r.x[i])) return false;
  }
  for (int i = 0; r.y && i < r.m; ++i) {
    if (!std::isfinite(r.y[i])) return false;
  }
  return true;
}

std::string sci(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.2e", v);
  return b;
}

std::string fixed2(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string kkt_text(const KktMeasures& k) {
  return "stat " + sci(static_cast<double>(k.stationarity)) + " primal " + sci(static_cast<double>(k.primal)) +
         " dual " + sci(static_cast<double>(k.dual)) + " compl " + sci(static_cast<double>(k.complementarity));
}

struct Verdictor {
  const Case& c;
  const ProblemRef& p;
  const Equilibration& eq;
  const qp::ResultView<double>& r;
  Outcome& o;
  Tolerances tol;

  void set(Verdict v, std::string d) {
    o.verdict = v;
    o.detail = std::move(d);
  }
  void optimal_claim() {
    o.kkt = kkt_measures(p, eq, r.x, r.y);
    o.has_kkt = true;
    const char* f = kkt_failure(o.kkt, tol);
    if (f) {
      set(Verdict::kWrongOptimal,
          std::string("KKT fails (") + f + "), truth " + truth_name(o.truth) + ": " + kkt_text(o.kkt));
    } else if (o.truth == Truth::kOptimal) {
      set(Verdict::kAgree, kkt_text(o.kkt));
    } else if (o.truth == Truth::kNonconvex) {
      // Nonconvex, but the answer may be a local minimizer: convex on its working set.
      std::vector<std::uint8_t> in_w(static_cast<size_t>(p.m), 0);
      for (int i = 0; r.active && i < p.m; ++i) in_w[i] = r.active[i] != qp::ActiveState::kInactive;
      const LD ev = reduced_hessian_min_eigenvalue(p, in_w.data());
      if (ev >= -tol.certificate) {
        set(Verdict::kAgree, "local minimizer (reduced Hessian on W: min eigenvalue " + sci(static_cast<double>(ev)) +
                                 " relative): " + kkt_text(o.kkt));
      } else {
        set(Verdict::kOther, "optimal at a KKT point with negative curvature on its working set (" +
                                 sci(static_cast<double>(ev)) + " relative): " + kkt_text(o.kkt));
      }
    } else {
      // The KKT test holds at its relative tolerance although the construction says there is
      // no optimum: the truth holds for the exact construction, the data are rounded (a
      // dependency or recession direction exact only to ~1e-16), so this is not called wrong.
      set(Verdict::kOther, std::string("optimal with KKT holding on a problem ") + truth_name(o.truth) +
                               " by construction (up to rounding): " + kkt_text(o.kkt));
    }
  }
  void certificate(const char* what, const double* v, const CertificateCheck& chk) {
    if (v == nullptr) return set(Verdict::kMissingCertificate, std::string(what) + " is nullptr");
    if (!chk.ok) {
      return set(Verdict::kInvalidCertificate, std::string(what) + ": " + chk.why + " (residual " +
                                                   sci(static_cast<double>(chk.residual)) + ", margin " +
                                                   sci(static_cast<double>(chk.margin)) + ")");
    }
    set(Verdict::kAgree, std::string(what) + " checked");
  }
  void infeasible_claim() {
    if (o.truth != Truth::kInfeasible)
      return set(Verdict::kFalseInfeasible, std::string("truth ") + truth_name(o.truth));
    certificate("farkas", r.farkas, check_farkas(p, eq, r.farkas, tol.certificate));
  }
  void unbounded_claim() {
    const bool ok_truth = o.truth == Truth::kUnbounded || (o.truth == Truth::kNonconvex && r.direction &&
                                                           check_unbounded(p, eq, r.direction, tol.certificate).ok);
    if (!ok_truth) return set(Verdict::kFalseUnbounded, std::string("truth ") + truth_name(o.truth));
    certificate("direction", r.direction, check_unbounded(p, eq, r.direction, tol.certificate));
  }
  void nonconvex_claim() {
    if (o.truth != Truth::kNonconvex) return set(Verdict::kFalseNonconvex, std::string("truth ") + truth_name(o.truth));
    std::vector<std::uint8_t> in_w(static_cast<size_t>(p.m), 0);
    for (int i = 0; r.active && i < p.m; ++i) in_w[i] = r.active[i] != qp::ActiveState::kInactive;
    certificate("direction", r.direction, check_nonconvex(p, eq, r.direction, in_w.data(), tol.certificate));
  }
  void run(int n_cap, int m_cap) {
    const qp::Status st = r.status;
    if (!finite_output(r, n_cap, m_cap)) return set(Verdict::kCrashOrNaN, "non-finite output");
    if (o.truth == Truth::kInvalidInput) {
      if (st == qp::Status::kInvalidInput) return set(Verdict::kAgree, "");
      return set(Verdict::kOther, std::string("invalid input accepted: ") + qp::to_string(st));
    }
    if (st == qp::Status::kInvalidInput) return set(Verdict::kOther, "valid input rejected");
    if (st == qp::Status::kNumericalError) return set(Verdict::kCrashOrNaN, "numerical_error");
    if (r.iterations > iteration_bound(c.n, c.m) || r.prox_iterations > kProxIterationBound) {
      return set(Verdict::kOverIterationBound,
                 "iterations " + std::to_string(r.iterations) + ", prox " + std::to_string(r.prox_iterations));
    }
    switch (st) {
      case qp::Status::kOptimal:
        return optimal_claim();
      case qp::Status::kInfeasible:
        return infeasible_claim();
      case qp::Status::kUnbounded:
        return unbounded_claim();
      case qp::Status::kNonconvex:
        return nonconvex_claim();
      case qp::Status::kInaccurate:
        return set(Verdict::kInaccurate, "");
      default:
        return set(Verdict::kOther, qp::to_string(st));
    }
  }
};

Outcome judge(const Case& c, const qp::ResultView<double>& r, int n_cap, int m_cap) {
  Outcome o;
  o.status = static_cast<int>(r.status);
  o.status_name = qp::to_string(r.status);
  o.iterations = r.iterations;
  o.prox_iterations = r.prox_iterations;
  const bool sane = r.n >= 0 && r.n <= n_cap && r.m >= 0 && r.m <= m_cap;
  if (sane && r.x) o.x.assign(r.x, r.x + r.n);
  if (sane && r.y) o.y.assign(r.y, r.y + r.m);
  if (c.truth == Truth::kInvalidInput) {
    o.truth = Truth::kInvalidInput;
    ProblemRef p;
    Equilibration eq;
    Verdictor v{c, p, eq, r, o, tolerances(0, 0)};
    v.run(n_cap, m_cap);
    return o;
  }
  const ProblemRef p = ref_of(c);
  const Equilibration eq = equilibrate(p);
  std::string why;
  std::vector<double> oracle_y;
  o.truth = resolve_truth(c, p, eq, &why, &oracle_y);
  if (o.truth == Truth::kUnknown) {
    o.verdict = Verdict::kNoTruth;
    o.detail = why;
    return o;
  }
  Verdictor v{c, p, eq, r, o, tolerances(c.n, c.m)};
  v.run(n_cap, m_cap);
  return o;
}

template <typename S>
void apply_action(S& s, const Case& c, const qp::ProblemView<double>& v) {
  switch (c.action) {
    case WarmAction::kNone:
      break;
    case WarmAction::kSetWorkingSet: {
      std::vector<qp::ActiveState> ws(c.ws.size());
      for (size_t i = 0; i < ws.size(); ++i) ws[i] = static_cast<qp::ActiveState>(c.ws[i]);
      s.set_working_set(ws.data(), c.m);
      break;
    }
    case WarmAction::kFromPointNaN:
    case WarmAction::kFromPointHuge:
    case WarmAction::kFromPointRandom:
      s.set_working_set_from_point(v, c.ws_x.data(), c.ws_tol);
      break;
    case WarmAction::kReset:
      s.reset();
      break;
  }
}

}  // namespace

struct Runner::Solvers {
  SmallSolver small, warm;
  LargeSolver large;
};

Runner::Runner() : s_(new Solvers) {}
Runner::~Runner() = default;

Outcome Runner::run(const Case& c) {
  const qp::ProblemView<double> v = view_of(c);
  const bool large = !c.view.over_capacity && (c.large || c.n > kSmallN || c.m > kSmallM);
  if (large) {
    s_->large.reset();
    s_->large.solve(v);
    return judge(c, s_->large.result(), kLargeN, kLargeM);
  }
  s_->small.reset();
  s_->small.solve(v);
  return judge(c, s_->small.result(), kSmallN, kSmallM);
}

std::vector<Outcome> Runner::run_sequence(const std::vector<Case>& seq) {
  std::vector<Outcome> out;
  s_->warm.reset();
  for (const Case& c : seq) {
    const qp::ProblemView<double> v = view_of(c);
    apply_action(s_->warm, c, v);
    const bool unchanged = c.pass_unchanged && !c.matrices_changed;
    s_->warm.solve(v, unchanged ? qp::Matrices::kUnchanged : qp::Matrices::kChanged);
    Outcome o = judge(c, s_->warm.result(), kSmallN, kSmallM);
    const Outcome cold = run(c);
    if (o.verdict == Verdict::kAgree && cold.status != o.status) {
      o.verdict = Verdict::kOther;
      o.detail = std::string("warm ") + o.status_name + " but cold " + cold.status_name;
    }
    out.push_back(std::move(o));
  }
  return out;
}

// ---- tally ------------------------------------------------------------------------------

void Tally::add(const Case& c, const Outcome& o) {
  const int v = static_cast<int>(o.verdict);
  family[static_cast<int>(c.family)][v] += 1;
  variant[std::string(family_name(c.family)) + "/" + c.variant][v] += 1;
}

void Tally::merge(const Tally& t) {
  for (const auto& [k, row] : t.family) {
    for (int v = 0; v < kVerdictCount; ++v) family[k][v] += row[v];
  }
  for (const auto& [k, row] : t.variant) {
    for (int v = 0; v < kVerdictCount; ++v) variant[k][v] += row[v];
  }
}

long Tally::total(Verdict v) const {
  long s = 0;
  for (const auto& [k, row] : family) s += row[static_cast<int>(v)];
  return s;
}

long Tally::cases() const {
  long s = 0;
  for (int v = 0; v < kVerdictCount; ++v) s += total(static_cast<Verdict>(v));
  return s;
}

namespace {

std::string table_row(const std::string& name, const Tally::Row& row) {
  long cases = 0;
  for (long v : row) cases += v;
  const long judged = cases - row[static_cast<int>(Verdict::kNoTruth)];
  std::string s = "| " + name + " | " + std::to_string(cases);
  for (int v = 0; v < kVerdictCount; ++v) s += " | " + std::to_string(row[v]);
  const double pct = judged > 0 ? 100.0 * static_cast<double>(row[0]) / static_cast<double>(judged) : 0.0;
  return s + " | " + fixed2(pct) + " |\n";
}

}  // namespace

std::string Tally::table(bool by_variant) const {
  std::string s = "| family | cases";
  for (int v = 0; v < kVerdictCount; ++v) s += std::string(" | ") + verdict_name(static_cast<Verdict>(v));
  s += " | agree % |\n|---|---";
  for (int v = 0; v <= kVerdictCount; ++v) s += "|---";
  s += "|\n";
  Row total{};
  for (const auto& [k, row] : family) {
    s += table_row(std::to_string(k) + " " + family_name(static_cast<Family>(k)), row);
    for (int v = 0; v < kVerdictCount; ++v) total[v] += row[v];
  }
  s += table_row("**all**", total);
  if (by_variant) {
    for (const auto& [k, row] : variant) s += table_row(k, row);
  }
  return s;
}

}  // namespace hqpctl::qp_adv
