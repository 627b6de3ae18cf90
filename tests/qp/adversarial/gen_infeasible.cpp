// Family 3: infeasible by construction (a Farkas vector y with A'y = 0 and a bound gap of
// 1e-4..1e-3 relative), barely feasible (the same construction with a slack of 1e-12..1e-7
// relative: a feasible point is known), and random problems whose feasibility the generator
// does not know (the feasibility oracle decides).
#include <cmath>

#include "gen_common.h"
#include "generator.h"

namespace hqpctl::qp_adv {
namespace {

std::vector<int> pick_support(int m, int k, Rng& rng) {
  std::vector<int> all(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) all[i] = i;
  for (int j = 0; j < k; ++j) std::swap(all[j], all[j + rng.next() % static_cast<std::uint64_t>(m - j)]);
  return std::vector<int>(all.begin(), all.begin() + k);
}

/// Farkas-built case: n variables, m general rows (support among them), optional box rows
/// (outside the support, containing x0), P definite or zero.
void farkas_case(Case& c, Rng& rng, int n, int m, bool lp, bool box, LD eps) {
  c.n = n;
  c.m = m;
  c.P = lp ? std::vector<double>(static_cast<size_t>(n) * n, 0.0)
           : random_definite(n, rng.log_uniform(-1, 2), rng.log_uniform(1, 4), rng);
  c.A = gaussian_matrix(m, n, rng);
  if (rng.chance(0.3)) {  // mild row scaling: the certificate must not depend on row norms
    for (int i = 0; i < m; ++i) {
      const double s = rng.log_uniform(-1, 1);
      for (int j = 0; j < n; ++j) row(c.A, n, i)[j] *= s;
    }
  }
  const int k = rng.integer(2, std::min(m, n + 1));
  const std::vector<double> x0 = random_point(n, 1.0, rng);
  build_farkas(c, pick_support(m, k, rng), x0, eps, rng);
  if (box) {
    // Box rows around x0 (never in the support): bounded LPs.
    int mm = c.m;
    append_identity_rows(c.A, n, &mm);
    c.m = mm;
    for (int j = 0; j < n; ++j) {
      const double w = rng.uniform(1.0, 10.0);
      c.l.push_back(x0[j] - w);
      c.u.push_back(x0[j] + w);
      if (!c.farkas.empty()) c.farkas.push_back(0.0);
    }
  }
  permute_rows(c, rng);
}

/// Random rows with narrow random intervals: feasible or not, about half and half.
void unknown_case(Case& c, Rng& rng) {
  const int n = rng.integer(2, 10);
  c.n = n;
  c.m = rng.integer(n, 25);
  c.P = random_definite(n, 1, rng.log_uniform(0, 3), rng);
  c.A = gaussian_matrix(c.m, n, rng);
  c.q = random_point(n, 1.0, rng);
  const std::vector<double> xc = random_point(n, 1.0, rng);
  c.l.assign(static_cast<size_t>(c.m), -kInf);
  c.u.assign(static_cast<size_t>(c.m), kInf);
  for (int i = 0; i < c.m; ++i) {
    LD s = 0, nrm = 0;
    for (int j = 0; j < n; ++j) {
      s += static_cast<LD>(row(c.A, n, i)[j]) * xc[j];
      nrm += std::fabs(row(c.A, n, i)[j]);
    }
    const LD centre = s + nrm * 0.3L * static_cast<LD>(rng.normal());
    const LD w = nrm * static_cast<LD>(rng.log_uniform(-2, 0));
    const int kind = rng.integer(0, 3);
    if (kind != 2) c.l[i] = static_cast<double>(centre - w);
    if (kind != 1) c.u[i] = static_cast<double>(centre + w);
  }
  c.truth = Truth::kUnknown;
}

}  // namespace

void gen_infeasible(Case& c, Rng& rng) {
  const double r = rng.unit();
  if (r < 0.13) {
    c.variant = "unknown_random";
    unknown_case(c, rng);
    return;
  }
  const LD infeasible_eps = rng.log_uniform(-4, -3);
  const LD feasible_eps = -static_cast<LD>(rng.log_uniform(-12, -7));
  const int n = rng.integer(2, 40), m = rng.integer(2, 100);
  if (r < 0.55) {
    c.variant = "infeasible_rel";
    farkas_case(c, rng, n, m, false, false, infeasible_eps);
  } else if (r < 0.65) {
    c.variant = "infeasible_lp_box";
    farkas_case(c, rng, n, std::min(m, 150 - n), true, true, infeasible_eps);
  } else if (r < 0.85) {
    c.variant = "barely_feasible";
    farkas_case(c, rng, n, m, false, false, feasible_eps);
  } else if (r < 0.98) {
    c.variant = "barely_feasible_lp_box";
    farkas_case(c, rng, n, std::min(m, 150 - n), true, true, feasible_eps);
  } else {
    c.variant = "infeasible_large";
    farkas_case(c, rng, rng.integer(60, 100), rng.integer(150, 300), false, false, infeasible_eps);
    c.large = true;
  }
}

}  // namespace hqpctl::qp_adv
