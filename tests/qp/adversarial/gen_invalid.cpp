// Family 8: invalid input (must give kInvalidInput, never NaN or a crash): NaN / +-Inf in
// P, q, A, NaN in l or u, l > u (relative and by one ulp), sizes zero, negative or over the
// solver's capacity, null pointers. Plus one *valid* control: IEEE +-inf as infinite bounds
// (accepted by the documented convention), whose truth is the KKT-built optimum.
#include <cmath>
#include <limits>

#include "gen_common.h"
#include "generator.h"

namespace hqpctl::qp_adv {
namespace {

constexpr const char* kVariants[] = {"nan_P",           "inf_P",
                                     "nan_q",           "inf_q",
                                     "nan_A",           "inf_A",
                                     "nan_l",           "nan_u",
                                     "l_gt_u",          "l_gt_u_ulp",
                                     "l_pinf_u_minf",   "n_zero",
                                     "n_negative",      "m_negative",
                                     "n_over_capacity", "m_over_capacity",
                                     "null_P",          "null_q",
                                     "null_A",          "null_l",
                                     "null_u",          "ieee_inf_bounds_valid"};
constexpr int kVariantCount = static_cast<int>(sizeof(kVariants) / sizeof(kVariants[0]));

/// Small capacities of the campaign's solver (judge.h): the over-capacity sizes exceed them.
constexpr int kSmallN = 64, kSmallM = 160;

void base(Case& c, Rng& rng, int n, int m) {
  c.n = n;
  c.m = m;
  c.P = random_definite(n, 1, rng.log_uniform(0, 3), rng);
  c.A = gaussian_matrix(m, n, rng);
  const std::vector<double> xstar = random_point(n, 1.0, rng);
  std::vector<RowPlan> plan = plan_rows(m, rng.integer(0, std::min(n - 1, m / 4)), rng.integer(0, n), rng);
  set_gaps(plan, c.A, n, xstar, 1, rng);
  build_from_kkt(c, plan, xstar);
}

int two_sided_row(const Case& c, Rng& rng) {
  for (int t = 0; t < 4 * c.m; ++t) {
    const int i = rng.integer(0, c.m - 1);
    if (lower_finite(c.l[i]) && upper_finite(c.u[i]) && c.l[i] < c.u[i]) return i;
  }
  return -1;
}

}  // namespace

void gen_invalid(Case& c, Rng& rng) {
  const int v = rng.integer(0, kVariantCount - 1);
  const std::string name = kVariants[v];
  c.variant = name;
  const bool over_n = name == "n_over_capacity", over_m = name == "m_over_capacity";
  const int n = over_n ? rng.integer(kSmallN + 1, kSmallN + 16) : rng.integer(1, 30);
  const int m = over_m ? rng.integer(kSmallM + 1, kSmallM + 40) : rng.integer(1, 60);
  base(c, rng, n, m);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = rng.sign() * std::numeric_limits<double>::infinity();
  const int i = rng.integer(0, n - 1), j = rng.integer(0, n - 1), r = rng.integer(0, m - 1);
  c.truth = Truth::kInvalidInput;
  if (name == "nan_P") c.P[static_cast<size_t>(i) * n + j] = nan;
  if (name == "inf_P") c.P[static_cast<size_t>(i) * n + j] = inf;
  if (name == "nan_q") c.q[i] = nan;
  if (name == "inf_q") c.q[i] = inf;
  if (name == "nan_A") row(c.A, n, r)[j] = nan;
  if (name == "inf_A") row(c.A, n, r)[j] = inf;
  if (name == "nan_l") c.l[r] = nan;
  if (name == "nan_u") c.u[r] = nan;
  if (name == "l_gt_u" || name == "l_gt_u_ulp") {
    const int t = two_sided_row(c, rng);
    const int row_i = t >= 0 ? t : r;
    if (t < 0) c.u[row_i] = c.l[row_i] = 1.0;
    c.l[row_i] = name == "l_gt_u" ? c.u[row_i] + 1e-3 * (1 + std::fabs(c.u[row_i]))
                                  : std::nextafter(c.u[row_i], std::numeric_limits<double>::infinity());
  }
  if (name == "l_pinf_u_minf") {
    c.l[r] = std::numeric_limits<double>::infinity();
    c.u[r] = -std::numeric_limits<double>::infinity();
  }
  if (name == "n_zero") c.view.n = 0;
  if (name == "n_negative") c.view.n = -rng.integer(1, 5);
  if (name == "m_negative") c.view.m = -rng.integer(1, 5);
  if (over_n || over_m) c.view.over_capacity = true;
  c.view.null_P = name == "null_P";
  c.view.null_q = name == "null_q";
  c.view.null_A = name == "null_A";
  c.view.null_l = name == "null_l";
  c.view.null_u = name == "null_u";
  if (name == "ieee_inf_bounds_valid") {
    for (int k = 0; k < m; ++k) {
      if (!lower_finite(c.l[k])) c.l[k] = -std::numeric_limits<double>::infinity();
      if (!upper_finite(c.u[k])) c.u[k] = std::numeric_limits<double>::infinity();
    }
    c.truth = Truth::kOptimal;
  } else {
    c.xstar.clear();
    c.ystar.clear();
    c.x0.clear();
  }
}

}  // namespace hqpctl::qp_adv
