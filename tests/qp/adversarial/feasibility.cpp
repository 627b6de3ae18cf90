// Feasibility oracle: phase 1 of the primal simplex method, dense tableau in long double,
// Bland's rule (smallest-index entering column, smallest-index leaving basic variable among
// ratio ties), on the oracle's equilibrated rows:
//
//   minimize  sum of violations v
//   subject to  a~_i z + s - v = u~_i  (finite upper),  a~_i z - s + v = l~_i  (finite lower),
//               a~_i z + v+ - v- = b~_i  (equality),  z = z+ - z- free,  s, v >= 0,
//
// a~_i = e_i a_i D, z = x / d. The start (z = 0, one slack or violation variable basic per
// row, rows sign-flipped so the right-hand side is >= 0) is feasible, so no phase 0 is needed.
// The optimum gives a point (checked: max_relative_violation <= 1e-12) or, through the duals
// of the final basis, a Farkas vector (checked by check_farkas). Neither checks: kUndecided.
#include <cmath>

#include "oracle.h"

namespace hqpctl::qp_adv {
namespace {

enum class Side { kUpper, kLower, kEquality };

struct Tableau {
  int rows = 0, cols = 0;         // cols excludes the right-hand side
  std::vector<LD> t;              // rows x (cols + 1), row-major
  std::vector<LD> cost, reduced;  // cols
  std::vector<int> basis;         // rows
  std::vector<int> con_row;       // problem row of each tableau row
  std::vector<Side> side;
  std::vector<int> flip;       // +1 / -1
  std::vector<int> start_col;  // the column basic at the start (unit after the flip)
  LD& at(int r, int c) { return t[static_cast<size_t>(r) * (cols + 1) + c]; }
};

Tableau build(const ProblemRef& p, const Equilibration& eq) {
  Tableau T;
  for (int i = 0; i < p.m; ++i) {
    const bool lf = lower_finite(p.l[i]), uf = upper_finite(p.u[i]);
    if (lf && uf && p.l[i] == p.u[i]) {
      T.con_row.push_back(i), T.side.push_back(Side::kEquality);
      continue;
    }
    if (uf) T.con_row.push_back(i), T.side.push_back(Side::kUpper);
    if (lf) T.con_row.push_back(i), T.side.push_back(Side::kLower);
  }
  T.rows = static_cast<int>(T.con_row.size());
  T.cols = 2 * p.n + 2 * T.rows;
  T.t.assign(static_cast<size_t>(T.rows) * (T.cols + 1), 0);
  T.cost.assign(static_cast<size_t>(T.cols), 0);
  T.basis.assign(static_cast<size_t>(T.rows), -1);
  T.flip.assign(static_cast<size_t>(T.rows), 1);
  T.start_col.assign(static_cast<size_t>(T.rows), -1);
  for (int r = 0; r < T.rows; ++r) {
    const int i = T.con_row[r];
    const Side sd = T.side[r];
    for (int j = 0; j < p.n; ++j) {
      const LD a = eq.e[i] * static_cast<LD>(p.A[static_cast<long>(i) * p.n + j]) * eq.d[j];
      T.at(r, j) = a;
      T.at(r, p.n + j) = -a;
    }
    const int c1 = 2 * p.n + 2 * r, c2 = c1 + 1;
    // c1: slack (or v+ for an equality), c2: violation (or v-).
    const LD b = eq.e[i] * static_cast<LD>(sd == Side::kLower ? p.l[i] : p.u[i]);
    const LD a1 = sd == Side::kLower ? -1 : 1;
    T.at(r, c1) = a1;
    T.at(r, c2) = -a1;
    T.at(r, T.cols) = b;
    T.cost[c2] = 1;
    if (sd == Side::kEquality) T.cost[c1] = 1;
    if (b < 0) {
      T.flip[r] = -1;
      for (int c = 0; c <= T.cols; ++c) T.at(r, c) = -T.at(r, c);
    }
    T.start_col[r] = T.at(r, c1) > 0 ? c1 : c2;
    T.basis[r] = T.start_col[r];
  }
  T.reduced = T.cost;
  for (int r = 0; r < T.rows; ++r) {
    const LD cb = T.cost[T.basis[r]];
    if (cb == 0) continue;
    for (int c = 0; c < T.cols; ++c) T.reduced[c] -= cb * T.at(r, c);
  }
  return T;
}

void pivot(Tableau& T, int pr, int pc) {
  const LD inv = 1 / T.at(pr, pc);
  for (int c = 0; c <= T.cols; ++c) T.at(pr, c) *= inv;
  T.at(pr, pc) = 1;
  for (int r = 0; r < T.rows; ++r) {
    if (r == pr) continue;
    const LD f = T.at(r, pc);
    if (f == 0) continue;
    for (int c = 0; c <= T.cols; ++c) T.at(r, c) -= f * T.at(pr, c);
    T.at(r, pc) = 0;
  }
  const LD f = T.reduced[pc];
  for (int c = 0; c < T.cols; ++c) T.reduced[c] -= f * T.at(pr, c);
  T.reduced[pc] = 0;
  T.basis[pr] = pc;
}

/// Pivot row of column pc by the ratio test (ties: smallest basic index), -1 if none.
int ratio_row(Tableau& T, int pc) {
  // Relative pivot threshold: a pivot far below its column's size (near-dependent rows)
  // would amplify rounding by its inverse, so it is not taken.
  LD cmax = 0;
  for (int r = 0; r < T.rows; ++r) cmax = std::fmax(cmax, std::fabs(T.at(r, pc)));
  const LD piv_tol = 1e-9L * cmax;
  int pr = -1;
  LD best = 0;
  for (int r = 0; r < T.rows; ++r) {
    const LD a = T.at(r, pc);
    if (a <= piv_tol) continue;
    const LD ratio = T.at(r, T.cols) / a;
    if (pr < 0 || ratio < best || (ratio == best && T.basis[r] < T.basis[pr])) {
      best = ratio;
      pr = r;
    }
  }
  return pr;
}

/// Bland's rule until optimal (no column with negative reduced cost has a usable pivot);
/// false if the pivot cap is hit.
bool run_simplex(Tableau& T, int* pivots) {
  const LD rc_tol = 1e-15L;
  const int cap = 20 * (T.rows + T.cols) + 100;
  for (*pivots = 0; *pivots < cap; ++*pivots) {
    int pc = -1, pr = -1;
    for (int c = 0; c < T.cols && pr < 0; ++c) {
      if (T.reduced[c] >= -rc_tol) continue;
      pr = ratio_row(T, c);  // a column without a positive entry (rounding) is passed over
      pc = c;
    }
    if (pr < 0) return true;
    pivot(T, pr, pc);
  }
  return false;
}

}  // namespace

Feasibility decide_feasibility(const ProblemRef& p, const Equilibration& eq) {
  Feasibility out;
  Tableau T = build(p, eq);
  const bool done = run_simplex(T, &out.pivots);
  std::vector<LD> z(static_cast<size_t>(2 * p.n), 0);
  out.min_violation = 0;
  for (int r = 0; r < T.rows; ++r) {
    const int b = T.basis[r];
    if (b < 2 * p.n) z[b] = T.at(r, T.cols);
    out.min_violation += T.cost[b] * T.at(r, T.cols);
  }
  if (!done) return out;
  out.x.assign(static_cast<size_t>(p.n), 0);
  for (int j = 0; j < p.n; ++j) out.x[j] = static_cast<double>(eq.d[j] * (z[j] - z[p.n + j]));
  const Tolerances tol = tolerances(p.n, p.m);
  if (max_relative_violation(p, out.x.data()) <= tol.feasible_point) {
    out.kind = Feasibility::Kind::kFeasible;
    return out;
  }
  // Duals: the start column of tableau row r was the unit e_r (after the flip), so its
  // reduced cost is cost - pi_r; pi of the unflipped row is flip * pi_r. A row's multiplier
  // on the original constraint is -pi (upper: >= 0, lower: <= 0), times e_i for the scaling.
  out.y.assign(static_cast<size_t>(p.m), 0);
  for (int r = 0; r < T.rows; ++r) {
    const int c = T.start_col[r];
    const LD pi = (T.cost[c] - T.reduced[c]) * T.flip[r];
    const int i = T.con_row[r];
    out.y[i] = static_cast<double>(static_cast<LD>(out.y[i]) - pi * eq.e[i]);
  }
  // Rounding leaves wrong-signed entries of ~1e-16 on rows without the matching bound:
  // clipped (the vector is then checked as it stands).
  for (int i = 0; i < p.m; ++i) {
    if ((out.y[i] > 0 && !upper_finite(p.u[i])) || (out.y[i] < 0 && !lower_finite(p.l[i]))) out.y[i] = 0.0;
  }
  if (check_farkas(p, eq, out.y.data(), tol.certificate).ok) out.kind = Feasibility::Kind::kInfeasible;
  return out;
}

}  // namespace hqpctl::qp_adv
