#include "qp_oracle.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "kkt_check.h"

namespace hqpctl::test {

QpOracle::QpOracle(hqp::QpBackend<double>& inner, int max_n, int max_m) : inner_(inner), max_n_(max_n), max_m_(max_m) {
  fP_.resize(static_cast<size_t>(max_n) * static_cast<size_t>(max_n));
  fq_.resize(static_cast<size_t>(max_n));
  fA_.resize(static_cast<size_t>(max_m) * static_cast<size_t>(max_n));
  fl_.resize(static_cast<size_t>(max_m));
  fu_.resize(static_cast<size_t>(max_m));
  fake_x_.resize(static_cast<size_t>(max_n));
}

void QpOracle::keep(const qp::ProblemView<double>& p, const char* what, double value) {
  ++findings;
  if (finding_) return;
  finding_ = true;
  std::snprintf(what_, sizeof what_, "%s %.3g", what, value);
  fn_ = p.n;
  fm_ = p.m;
  for (int i = 0; i < p.n; ++i) {
    fq_[static_cast<size_t>(i)] = p.q[i];
    for (int j = 0; j < p.n; ++j) fP_[static_cast<size_t>(i * p.n + j)] = p.P[i * p.ldp + j];
  }
  for (int k = 0; k < p.m; ++k) {
    fl_[static_cast<size_t>(k)] = p.l[k];
    fu_[static_cast<size_t>(k)] = p.u[k];
    for (int j = 0; j < p.n; ++j) fA_[static_cast<size_t>(k * p.n + j)] = p.A[k * p.lda + j];
  }
}

void QpOracle::check(const qp::ProblemView<double>& p, const qp::ResultView<double>& r) {
  if (trace != nullptr) {
    const KktReport t = r.x && r.y ? kkt_check(p, r.x, r.y) : KktReport{};
    std::fprintf(trace,
                 "    QP n %d m %d: %s steps %d prox %d | own kkt st %.2g pr %.2g co %.2g | "
                 "check st %.2Lg pr %.2Lg du %.2Lg co %.2Lg\n",
                 p.n, p.m, qp::to_string(r.status), r.iterations, r.prox_iterations, r.kkt.stationarity, r.kkt.primal,
                 r.kkt.complementarity, t.stationarity, t.primal, t.dual, t.complementarity);
  }
  if (r.status != qp::Status::kOptimal || r.x == nullptr || r.y == nullptr) return;
  ++optimal;
  const KktReport rep = kkt_check(p, r.x, r.y);
  if (!rep.finite) {
    keep(p, "optimal with non-finite x or y", 0.0);
    return;
  }
  using LD = long double;
  const LD eps = std::numeric_limits<double>::epsilon();
  const LD ptol = static_cast<LD>(inner_.options().primal_tol);
  LD worst_primal = 0.0L;
  for (int k = 0; k < p.m; ++k) {
    LD s = 0.0L, mag = 0.0L;
    for (int j = 0; j < p.n; ++j) {
      const LD t = static_cast<LD>(p.A[k * p.lda + j]) * r.x[j];
      s += t;
      mag += std::fabs(t);
    }
    LD v = 0.0L, b = 0.0L;
    if (p.u[k] < qp::kInfinity && s > p.u[k]) v = s - p.u[k], b = p.u[k];
    if (p.l[k] > -qp::kInfinity && s < p.l[k]) v = p.l[k] - s, b = p.l[k];
    const LD lim = 1e3L * ptol * (1.0L + std::fabs(b)) + 16.0L * eps * mag;
    if (v > lim) worst_primal = std::max(worst_primal, v / lim);
  }
  if (worst_primal > 1.0L) {
    keep(p, "optimal, primal violation / documented tolerance", static_cast<double>(worst_primal));
    return;
  }
  if (rep.stationarity > 1e-8L) {
    // the contract's norm-wise form before calling it a finding
    LD rmax = 0.0L, scale = 1.0L;
    for (int i = 0; i < p.n; ++i) {
      LD g = p.q[i], mag = std::fabs(static_cast<LD>(p.q[i]));
      for (int j = 0; j < p.n; ++j) {
        const LD t = static_cast<LD>(p.P[i * p.ldp + j]) * r.x[j];
        g += t;
        mag += std::fabs(t);
      }
      for (int k = 0; k < p.m; ++k) {
        const LD t = static_cast<LD>(p.A[k * p.lda + i]) * r.y[k];
        g += t;
        mag += std::fabs(t);
      }
      rmax = std::max(rmax, std::fabs(g));
      scale = std::max(scale, mag);
    }
    if (rmax > 1e-8L * scale) {
      keep(p, "optimal, stationarity (scaled)", static_cast<double>(rep.stationarity));
      return;
    }
  }
  if (rep.dual > 1e-8L)
    keep(p, "optimal, dual sign (scaled)", static_cast<double>(rep.dual));
  else if (rep.complementarity > 1e-8L)
    keep(p, "optimal, complementarity (scaled)", static_cast<double>(rep.complementarity));
}

qp::Status QpOracle::solve(const qp::ProblemView<double>& p) {
  ++solves;
  faulted_ = false;
  return answer(p, inner_.solve(p));
}

qp::Status QpOracle::solve_new_q(const qp::ProblemView<double>& p) {
  ++solves;
  faulted_ = false;
  return answer(p, inner_.solve_new_q(p));
}

qp::Status QpOracle::answer(const qp::ProblemView<double>& p, qp::Status st) {
  check(p, inner_.result());
  if (fault_rate_ <= 0.0 || std::uniform_real_distribution<double>(0.0, 1.0)(rng_) >= fault_rate_) return st;
  // Falsify the answer: any status but "optimal" (an optimal with a wrong x cannot be detected
  // by its caller without a certificate of its own), and any x.
  static constexpr qp::Status kLies[] = {qp::Status::kMaxIterations,  qp::Status::kInfeasible,   qp::Status::kUnbounded,
                                         qp::Status::kNonconvex,      qp::Status::kInvalidInput, qp::Status::kNotSolved,
                                         qp::Status::kNumericalError, qp::Status::kInaccurate};
  fake_ = inner_.result();
  fake_.status = kLies[std::uniform_int_distribution<int>(0, 7)(rng_)];
  const int xmode = std::uniform_int_distribution<int>(0, 4)(rng_);
  std::normal_distribution<double> N(0.0, 10.0);
  for (int j = 0; j < p.n; ++j) {
    const double own = fake_.x != nullptr ? fake_.x[j] : 0.0;
    double v = own;
    if (xmode == 1) v = 0.0;
    if (xmode == 2) v = 1e30;
    if (xmode == 3) v = std::numeric_limits<double>::quiet_NaN();
    if (xmode == 4) v = own + N(rng_);
    fake_x_[static_cast<size_t>(j)] = v;
  }
  fake_.x = fake_x_.data();
  faulted_ = true;
  if (trace != nullptr) std::fprintf(trace, "    -> falsified: %s, x mode %d\n", qp::to_string(fake_.status), xmode);
  ++faults;
  return fake_.status;
}

qp::ResultView<double> QpOracle::result() const { return faulted_ ? fake_ : inner_.result(); }

std::string QpOracle::finding_json() const {
  std::string s = "{\"P\": [";
  char buf[40];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    s += buf;
  };
  for (int i = 0; i < fn_; ++i) {
    s += i ? ",\n  [" : "[";
    for (int j = 0; j < fn_; ++j) {
      if (j) s += ", ";
      num(fP_[static_cast<size_t>(i * fn_ + j)]);
    }
    s += "]";
  }
  s += "],\n \"q\": [";
  for (int i = 0; i < fn_; ++i) {
    if (i) s += ", ";
    num(fq_[static_cast<size_t>(i)]);
  }
  s += "],\n \"r\": 0,\n \"A\": [";
  for (int k = 0; k < fm_; ++k) {
    s += k ? ",\n  [" : "[";
    for (int j = 0; j < fn_; ++j) {
      if (j) s += ", ";
      num(fA_[static_cast<size_t>(k * fn_ + j)]);
    }
    s += "]";
  }
  s += "],\n \"l\": [";
  for (int k = 0; k < fm_; ++k) {
    if (k) s += ", ";
    num(std::max(-1e20, fl_[static_cast<size_t>(k)]));
  }
  s += "],\n \"u\": [";
  for (int k = 0; k < fm_; ++k) {
    if (k) s += ", ";
    num(std::min(1e20, fu_[static_cast<size_t>(k)]));
  }
  s += "]}\n";
  return s;
}

}  // namespace hqpctl::test
