// Family 9: warm-start sequences. P and A fixed (except one optional real change, solved
// with Matrices::kChanged), q, l, u drifting; a Farkas dependency is built into A so that
// some steps are infeasible by construction (1e-4..1e-3 relative) and the next ones feasible
// again. Before a solve, a garbage warm start may be injected through the public API only:
// random working sets (set_working_set), set_working_set_from_point with NaN, +-1e300 or
// random points and huge tolerances, reset(). Matrices::kUnchanged is passed only when P
// and A are bit-identical to the previous step (anything else would break the contract).
#include <cmath>

#include "gen_common.h"
#include "generator.h"

namespace hqpctl::qp_adv {
namespace {

struct Base {
  int n = 0, m = 0;
  std::vector<double> P, A, q0, x0, gap;
  std::vector<Kind> kind;
  std::vector<bool> eq;
  std::vector<int> support;
  std::vector<LD> y;  // Farkas vector on the support
  std::vector<double> phase;
  bool box = false;
};

Base make_base(Rng& rng) {
  Base b;
  b.n = rng.integer(2, 30);
  const int n = b.n;
  const int mg = rng.integer(std::max(2, n / 2), std::min(2 * n + 20, 110));
  b.box = rng.chance(0.3);
  if (b.box) {
    const LdMat Q = random_orthogonal(n, rng);
    std::vector<LD> lam(static_cast<size_t>(n), 0);
    const int rank = rng.integer(0, n - 1);
    for (int k = 0; k < rank; ++k) lam[k] = static_cast<LD>(rng.log_uniform(-2, 1));
    b.P = from_spectrum(Q, lam);
  } else {
    b.P = random_definite(n, rng.log_uniform(-1, 1), rng.log_uniform(1, 6), rng);
  }
  b.m = mg;
  b.A = gaussian_matrix(mg, n, rng);
  const int k = rng.integer(2, std::min(mg, n + 1));
  b.y.assign(static_cast<size_t>(mg), 0);
  for (int i = 0; i < k; ++i) {
    b.support.push_back(i);
    b.y[i] = rng.sign() * rng.log_uniform(-1, 1);
  }
  project_support(b.A, n, b.support, b.y);
  if (b.box) append_identity_rows(b.A, n, &b.m);
  b.x0 = random_point(n, 1.0, rng);
  b.q0 = random_point(n, 1.0, rng);
  for (int i = 0; i < b.m; ++i) {
    const int t = rng.integer(0, 9);
    const bool box_row = i >= mg;
    b.eq.push_back(!box_row && t == 0);
    b.kind.push_back(box_row || t < 5 ? Kind::kBoth : (t < 8 ? Kind::kLowerOnly : Kind::kUpperOnly));
    LD s = 0;
    for (int j = 0; j < n; ++j) s += std::fabs(b.A[static_cast<size_t>(i) * n + j]) * (1 + std::fabs(b.x0[j]));
    b.gap.push_back(static_cast<double>(s * static_cast<LD>(rng.log_uniform(-2, 0))));
  }
  for (int i = 0; i < b.m + 2 * n; ++i) b.phase.push_back(rng.uniform(0, 6.283));
  return b;
}

/// Bounds of step t: around s = A x0(t); on an infeasible step the support rows are moved
/// past each other by eps (Farkas: sum (u y+ - l y-) = -sum |y_i| eps_i).
void step_bounds(const Base& b, Case& c, const std::vector<double>& xt, bool infeasible, LD eps, int t) {
  const int n = b.n;
  c.l.assign(static_cast<size_t>(b.m), -kInf);
  c.u.assign(static_cast<size_t>(b.m), kInf);
  for (int i = 0; i < b.m; ++i) {
    LD s = 0, tt = 0;
    for (int j = 0; j < n; ++j) {
      const LD v = static_cast<LD>(c.A[static_cast<size_t>(i) * n + j]) * xt[j];
      s += v;
      tt += std::fabs(v);
    }
    const bool in_s = i < static_cast<int>(b.support.size());
    if (infeasible && in_s) {
      const LD delta = eps * (tt + std::fabs(s));
      if (b.y[i] > 0) {
        c.u[i] = static_cast<double>(s - delta);
        if (b.eq[i]) c.l[i] = c.u[i];
      } else {
        c.l[i] = static_cast<double>(s + delta);
        if (b.eq[i]) c.u[i] = c.l[i];
      }
      continue;
    }
    if (b.eq[i]) {
      c.l[i] = c.u[i] = static_cast<double>(s);
      continue;
    }
    const LD g = static_cast<LD>(b.gap[i]) * (0.6L + 0.4L * std::sin(0.25L * t + static_cast<LD>(b.phase[i])));
    if (b.kind[i] != Kind::kUpperOnly) c.l[i] = static_cast<double>(s - g);
    if (b.kind[i] != Kind::kLowerOnly) c.u[i] = static_cast<double>(s + g);
  }
}

void warm_action(Case& c, Rng& rng) {
  const double r = rng.unit();
  const int n = c.n, m = c.m;
  if (r < 0.55) return;
  if (r < 0.67) {
    c.action = WarmAction::kSetWorkingSet;
    c.ws.assign(static_cast<size_t>(m), 0);
    for (auto& s : c.ws) s = rng.chance(0.3) ? static_cast<std::uint8_t>(rng.integer(1, 3)) : 0;
  } else if (r < 0.74) {
    c.action = WarmAction::kFromPointNaN;
    c.ws_x = random_point(n, 1.0, rng);
    for (auto& v : c.ws_x) {
      if (rng.chance(0.5)) v = std::nan("");
    }
    c.ws_tol = rng.log_uniform(-9, 0);
  } else if (r < 0.81) {
    c.action = WarmAction::kFromPointHuge;
    c.ws_x.assign(static_cast<size_t>(n), 0.0);
    for (auto& v : c.ws_x) v = rng.sign() * 1e300;
    c.ws_tol = rng.chance(0.5) ? 1e300 : rng.log_uniform(-9, 0);
  } else if (r < 0.90) {
    c.action = WarmAction::kFromPointRandom;
    c.ws_x = random_point(n, rng.log_uniform(-3, 3), rng);
    c.ws_tol = rng.chance(0.3) ? 1e300 : rng.log_uniform(-12, 3);
  } else if (r < 0.95) {
    c.action = WarmAction::kReset;
  }
}

}  // namespace

std::vector<Case> gen_warm_sequence(std::uint64_t seed, Rng& rng) {
  Base b = make_base(rng);
  const int n = b.n;
  const int change_at = rng.chance(0.25) ? rng.integer(2, kWarmSteps - 2) : -1;
  const LD eps = rng.log_uniform(-4, -3);
  std::vector<Case> seq;
  std::vector<double> A = b.A, P = b.P;
  for (int t = 0; t < kWarmSteps; ++t) {
    Case c;
    c.family = Family::kWarmStart;
    c.variant = b.box ? "warm_semidef_box" : "warm_definite";
    c.seed = seed;
    c.step = t;
    c.n = n;
    c.m = b.m;
    if (t == change_at) {
      // A real change of P and A (the support rows keep their dependency: scaled as a whole).
      for (auto& p : P) p *= 1.01;
      for (int i = static_cast<int>(b.support.size()); i < b.m; ++i) {
        if (b.box && i >= b.m - n) continue;
        for (int j = 0; j < n; ++j) A[static_cast<size_t>(i) * n + j] += 1e-3 * rng.normal();
      }
    }
    c.P = P;
    c.A = A;
    c.matrices_changed = t == 0 || t == change_at;
    c.pass_unchanged = !c.matrices_changed && rng.chance(0.8);
    std::vector<double> xt(static_cast<size_t>(n));
    c.q.resize(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) {
      xt[j] = b.x0[j] + 0.5 * std::sin(0.3 * t + b.phase[static_cast<size_t>(b.m + j)]);
      c.q[j] = b.q0[j] * (1.0 + 0.3 * std::sin(0.2 * t + b.phase[static_cast<size_t>(b.m + n + j)]));
    }
    const bool infeasible = t > 0 && rng.chance(0.15);
    step_bounds(b, c, xt, infeasible, eps, t);
    if (infeasible) {
      c.truth = Truth::kInfeasible;
      c.farkas.assign(static_cast<size_t>(b.m), 0.0);
      for (int i : b.support) c.farkas[i] = static_cast<double>(b.y[i]);
    } else {
      c.truth = Truth::kOptimal;
      c.x0 = xt;
    }
    if (t > 0) warm_action(c, rng);
    seq.push_back(std::move(c));
  }
  return seq;
}

}  // namespace hqpctl::qp_adv
