// Family 4: badly scaled problems that are equivalent (by a positive diagonal scaling of the
// variables and the rows) to well-conditioned ones: variables scaled by 10^+-11, rows by
// 1e-83, rows by 1e+150 / 1e-150. The ground truth and its certificates map through the
// scaling exactly (gen_common.cpp: rescale).
#include <cmath>

#include "gen_common.h"
#include "generator.h"

namespace hqpctl::qp_adv {
namespace {

/// Well-conditioned base: definite KKT (cond 10..1e3), LP on a box (KKT), or infeasible.
void base_case(Case& c, Rng& rng, int kind) {
  const int n = rng.integer(2, 40);
  c.n = n;
  if (kind == 2) {  // infeasible by 1e-4..1e-3 relative
    c.m = rng.integer(2, 80);
    c.P = random_definite(n, 1, rng.log_uniform(1, 3), rng);
    c.A = gaussian_matrix(c.m, n, rng);
    std::vector<int> s;
    const int k = rng.integer(2, std::min(c.m, n + 1));
    for (int i = 0; i < k; ++i) s.push_back(i);
    build_farkas(c, s, random_point(n, 1.0, rng), rng.log_uniform(-4, -3), rng);
    return;
  }
  c.m = rng.integer(1, 60);
  c.A = gaussian_matrix(c.m, n, rng);
  if (kind == 1) {
    c.P.assign(static_cast<size_t>(n) * n, 0.0);
    append_identity_rows(c.A, n, &c.m);
  } else {
    c.P = random_definite(n, rng.log_uniform(-1, 1), rng.log_uniform(1, 3), rng);
  }
  const std::vector<double> xstar = random_point(n, 1.0, rng);
  std::vector<RowPlan> plan =
      plan_rows(c.m, rng.integer(0, std::min(n - 1, c.m / 4)), kind == 1 ? n : rng.integer(0, n), rng);
  if (kind == 1) {
    for (int i = c.m - n; i < c.m; ++i) plan[i].kind = Kind::kBoth;
  }
  set_gaps(plan, c.A, n, xstar, 1, rng, -2, 0);
  build_from_kkt(c, plan, xstar);
}

/// Rows to be multiplied by 1e+150 must have bounds 0 or infinite (|bound| * 1e150 stays
/// below the infinity convention 1e20 only for 0): each such row is made active at x* with
/// bound exactly 0 (a_i projected orthogonal to x*) or inactive one-sided with bound 0.
void huge_row_case(Case& c, Rng& rng, std::vector<LD>* S) {
  const int n = rng.integer(2, 40);
  c.n = n;
  c.m = rng.integer(2, 60);
  c.P = random_definite(n, rng.log_uniform(-1, 1), rng.log_uniform(1, 3), rng);
  c.A = gaussian_matrix(c.m, n, rng);
  const std::vector<double> xstar = random_point(n, 1.0, rng);
  LD xx = 0;
  for (double v : xstar) xx += static_cast<LD>(v) * v;
  std::vector<RowPlan> plan = plan_rows(c.m, 0, 0, rng);
  S->assign(static_cast<size_t>(c.m), 1e-150L);
  for (int i = 0; i < c.m; ++i) {
    if (!rng.chance(0.6)) continue;
    (*S)[i] = 1e150L;
    double* a = row(c.A, n, i);
    LD s = 0;
    for (int j = 0; j < n; ++j) s += static_cast<LD>(a[j]) * xstar[j];
    RowPlan& p = plan[i];
    if (rng.chance(0.5)) {  // active, bound 0
      for (int j = 0; j < n; ++j) a[j] = static_cast<double>(a[j] - s * xstar[j] / xx);
      const int side = rng.integer(0, 2);
      p.role = side == 0 ? Role::kEquality : (side == 1 ? Role::kLower : Role::kUpper);
      p.kind = side == 1 ? Kind::kLowerOnly : Kind::kUpperOnly;
      p.y = (side == 1 ? -1 : 1) * static_cast<LD>(rng.log_uniform(-2, 1));
    } else {  // inactive one-sided, the bound at 0 on the far side
      p.role = Role::kInactive;
      p.kind = s > 0 ? Kind::kLowerOnly : Kind::kUpperOnly;
      p.gap = std::fabs(s);
    }
  }
  build_from_kkt(c, plan, xstar);
  for (int i = 0; i < c.m; ++i) {
    if ((*S)[i] < 1) continue;
    if (lower_finite(c.l[i])) c.l[i] = 0.0;
    if (upper_finite(c.u[i])) c.u[i] = 0.0;
  }
}

}  // namespace

void gen_scaling(Case& c, Rng& rng) {
  const double r = rng.unit();
  std::vector<LD> D, S;
  for (int attempt = 0; attempt < 8; ++attempt) {
    Case b;
    b.family = c.family;
    b.seed = c.seed;
    b.index = c.index;
    if (r < 0.25) {
      const int kind = rng.integer(0, 2);
      b.variant = kind == 0 ? "var_1e11" : (kind == 1 ? "var_1e11_lp_box" : "var_1e11_infeasible");
      base_case(b, rng, kind);
      D.resize(static_cast<size_t>(b.n));
      for (auto& d : D) d = std::pow(10.0L, static_cast<LD>(rng.uniform(-11, 11)));
      S.assign(static_cast<size_t>(b.m), 1);
    } else if (r < 0.5) {
      const int kind = rng.integer(0, 2);
      const bool all = rng.chance(0.5);
      b.variant = std::string(all ? "rows_1e-83" : "some_rows_1e-83") +
                  (kind == 1 ? "_lp_box" : (kind == 2 ? "_infeasible" : ""));
      base_case(b, rng, kind);
      D.assign(static_cast<size_t>(b.n), 1);
      S.resize(static_cast<size_t>(b.m));
      for (auto& s : S) s = all || rng.chance(0.5) ? 1e-83L : 1;
    } else if (r < 0.75) {
      b.variant = "rows_1e+-150";
      huge_row_case(b, rng, &S);
      D.assign(static_cast<size_t>(b.n), 1);
    } else {
      const int kind = rng.integer(0, 2);
      b.variant = kind == 2 ? "rows_1e-150_var_1e3_infeasible" : "rows_1e-150_var_1e3";
      base_case(b, rng, kind);
      D.resize(static_cast<size_t>(b.n));
      for (auto& d : D) d = std::pow(10.0L, static_cast<LD>(rng.uniform(-3, 3)));
      S.resize(static_cast<size_t>(b.m));
      for (auto& s : S) s = rng.chance(0.5) ? 1e-150L : std::pow(10.0L, static_cast<LD>(rng.uniform(-2, 2)));
    }
    if (rescale(b, D, S)) {
      permute_rows(b, rng);
      c = b;
      return;
    }
  }
  c.variant = "rescale_failed";  // never seen; the self-test would flag the truth
  c.truth = Truth::kUnknown;
}

}  // namespace hqpctl::qp_adv
