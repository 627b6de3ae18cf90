#include "adversarial_hqp.h"

#include <cmath>
#include <limits>
#include <random>

#include "quadruped_stack.h"

namespace hqpctl::test {

namespace {

constexpr double kInf = 1e20;

class Gen {
 public:
  explicit Gen(std::uint64_t seed) : rng_(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
  double u() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  double g() { return std::normal_distribution<double>(0.0, 1.0)(rng_); }
  int i(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool p(double prob) { return u() < prob; }
  double pow10(double lo, double hi) { return std::pow(10.0, lo + (hi - lo) * u()); }
  Eigen::RowVectorXd gauss_row(int n) {
    Eigen::RowVectorXd r(n);
    for (int j = 0; j < n; ++j) r(j) = g();
    return r;
  }

 private:
  std::mt19937_64 rng_;
};

struct Builder {
  Gen& r;
  int n;
  Eigen::VectorXd x0;  // a point the "consistent" rows go through
  std::vector<Eigen::RowVectorXd> earlier;
  bool allow_near_dependent = false;  // per case: near-dependent rows may be drawn
  bool allow_wild_rows = false;       // per case: row scales beyond 10^±2 may be drawn
  bool near_dependent = false;
  bool wild_scale = false;
  bool tiny_box = false;
  std::string features;

  void note(const char* f) {
    if (features.find(f) != std::string::npos) return;
    if (!features.empty()) features += ",";
    features += f;
  }

  Eigen::RowVectorXd row() {
    const double k = r.u();
    Eigen::RowVectorXd a;
    if (k < 0.45 || earlier.empty()) {
      a = r.gauss_row(n);
    } else if (k < 0.58) {
      a = Eigen::RowVectorXd::Zero(n);  // sparse: one or two unit entries
      a(r.i(0, n - 1)) = r.p(0.5) ? 1.0 : -1.0;
      if (r.p(0.5)) a(r.i(0, n - 1)) += r.g();
      note("sparse");
    } else if (k < 0.72) {
      const double f[] = {1.0, -1.0, 2.0, -0.5, 1e3, 1e-3};
      a = earlier[static_cast<size_t>(r.i(0, static_cast<int>(earlier.size()) - 1))] * f[r.i(0, 5)];
      note("duplicate");
    } else if (k < 0.84) {
      a = Eigen::RowVectorXd::Zero(n);
      const int cnt = r.i(2, 3);
      for (int c = 0; c < cnt; ++c)
        a += r.g() * earlier[static_cast<size_t>(r.i(0, static_cast<int>(earlier.size()) - 1))];
      note("dependent");
    } else if (k < 0.90 && allow_near_dependent) {
      a = Eigen::RowVectorXd::Zero(n);
      for (int c = 0; c < 2; ++c)
        a += r.g() * earlier[static_cast<size_t>(r.i(0, static_cast<int>(earlier.size()) - 1))];
      a += r.pow10(-13, -5) * r.gauss_row(n);
      near_dependent = true;
      note("near_dependent");
    } else if (k < 0.94) {
      a = Eigen::RowVectorXd::Zero(n);
      note("zero_row");
    } else {
      a = r.gauss_row(n);
    }
    if (r.p(0.08)) {
      const double s = allow_wild_rows ? r.pow10(-6, 6) : r.pow10(-2, 2);
      a *= s;
      if (s > 1e2 || s < 1e-2) wild_scale = true;
      note("row_scale");
    }
    earlier.push_back(a);
    return a;
  }

  double eq_weight() {
    const double k = r.u();
    if (k < 0.05) {
      note("zero_weight");
      return 0.0;
    }
    if (k < 0.75) return 1.0;
    return r.pow10(-3, 3);
  }
  double slack_weight() { return r.p(0.7) ? 1.0 : r.pow10(-3, 3); }

  void equality(DenseLevel& L, bool consistent) {
    const Eigen::RowVectorXd a = row();
    const double g = a.dot(x0);
    const double k = r.u();
    double b = g;                                                                             // consistent
    if (!consistent && k > 0.4) b = g + (1.0 + a.norm()) * r.g() * (r.p(0.2) ? 100.0 : 1.0);  // conflicting
    add_eq(L, a, b, eq_weight());
  }

  // One inequality row (or a contradictory pair). feasible_only: every row holds at x0.
  void inequality(DenseLevel& L, bool feasible_only, const Eigen::VectorXd& center) {
    const Eigen::RowVectorXd c = row();
    const double g = c.dot(center);
    const double sz = 1.0 + c.norm();
    const double k = feasible_only ? 0.6 * r.u() : r.u();
    const double w = slack_weight();
    if (k < 0.22) {
      add_in(L, c, g - sz * r.u(), g + sz * r.u(), w);
    } else if (k < 0.34) {
      add_in(L, c, -kInf, g + sz * r.u() * 0.3, w);
    } else if (k < 0.46) {
      add_in(L, c, g - sz * r.u() * 0.3, kInf, w);
    } else if (k < 0.52) {
      add_in(L, c, g, g, w);  // soft equality
      note("lo_eq_hi");
    } else if (k < 0.56) {
      const double h = sz * r.pow10(-9, -6);
      add_in(L, c, g - h, g + h, w);
      tiny_box = true;
      note("tiny_box");
    } else if (k < 0.60) {
      add_in(L, c, -kInf, kInf, w);
      note("free_row");
    } else if (k < 0.72) {
      add_in(L, c, g + sz * (0.2 + r.u()), kInf, w);  // excludes the center
      note("violated_at_center");
    } else if (k < 0.80) {
      const double t = g + sz * r.g();
      add_in(L, c, t, t, w);
      note("conflicting_lo_eq_hi");
    } else if (k < 0.90) {
      const double t = g + sz * r.g();
      add_in(L, c, t + sz * (0.3 + r.u()), kInf, w);  // contradictory pair
      const double f = r.p(0.5) ? 1.0 : 2.0;
      add_in(L, c * f, -kInf, f * t, slack_weight());
      note("contradictory_pair");
    } else {
      add_in(L, c, g - sz * r.u(), g + sz * r.u(), w);
    }
  }
};

// Replaces every number of d by fresh random data of the same shape (same sizes, same QP
// sizes downstream): a stack whose working sets are garbage for the case.
DenseStack same_shape_random(const DenseStack& d, Gen& r) {
  DenseStack o = d;
  for (DenseLevel& L : o.levels) {
    for (int i = 0; i < L.A.rows(); ++i) {
      L.A.row(i) = r.gauss_row(d.n);
      L.b(i) = 3.0 * r.g();
      L.we(i) = 1.0;
    }
    for (int i = 0; i < L.C.rows(); ++i) {
      L.C.row(i) = r.gauss_row(d.n);
      const double m = r.g();
      const double k = r.u();
      L.lo(i) = k < 0.3 ? -kInf : m - r.u();
      L.hi(i) = k > 0.7 ? kInf : m + r.u();
      L.wi(i) = 1.0;
    }
  }
  return o;
}

DenseStack perturbed(const DenseStack& d, Gen& r) {
  DenseStack o = d;
  for (DenseLevel& L : o.levels) {
    for (int i = 0; i < L.A.rows(); ++i) {
      for (int j = 0; j < d.n; ++j) L.A(i, j) *= 1.0 + 1e-3 * r.g();
      L.b(i) += 1e-2 * r.g();
    }
    for (int i = 0; i < L.C.rows(); ++i) {
      for (int j = 0; j < d.n; ++j) L.C(i, j) *= 1.0 + 1e-3 * r.g();
      const double s = 1e-2 * r.g();
      if (L.lo(i) > -kInf) L.lo(i) += s;
      if (L.hi(i) < kInf) L.hi(i) += s;
    }
  }
  return o;
}

// Plants one invalid entry; returns false if the stack has nothing to corrupt.
bool plant_invalid(DenseStack& d, Gen& r, std::string& what) {
  std::vector<std::pair<int, int>> eq, in;  // (level, row)
  for (int p = 0; p < static_cast<int>(d.levels.size()); ++p) {
    for (int i = 0; i < d.levels[p].A.rows(); ++i) eq.emplace_back(p, i);
    for (int i = 0; i < d.levels[p].C.rows(); ++i) in.emplace_back(p, i);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const int kind = r.i(0, 12);
  if (kind <= 4 && !eq.empty()) {
    const auto [p, i] = eq[static_cast<size_t>(r.i(0, static_cast<int>(eq.size()) - 1))];
    DenseLevel& L = d.levels[static_cast<size_t>(p)];
    const int j = r.i(0, d.n - 1);
    switch (kind) {
      case 0:
        L.A(i, j) = nan;
        what = "nan_in_A";
        break;
      case 1:
        L.A(i, j) = r.p(0.5) ? inf : -inf;
        what = "inf_in_A";
        break;
      case 2:
        L.b(i) = r.p(0.5) ? nan : inf;
        what = "nan_or_inf_in_b";
        break;
      case 3:
        L.A(i, j) = 1e151;
        what = "huge_in_A";
        break;
      default:
        L.we(i) = r.p(0.5) ? -1.0 : nan;
        what = "bad_eq_weight";
        break;
    }
    return true;
  }
  if (in.empty()) return false;
  const auto [p, i] = in[static_cast<size_t>(r.i(0, static_cast<int>(in.size()) - 1))];
  DenseLevel& L = d.levels[static_cast<size_t>(p)];
  const int j = r.i(0, d.n - 1);
  switch (kind) {
    case 5:
      L.C(i, j) = nan;
      what = "nan_in_C";
      break;
    case 6:
      L.C(i, j) = -inf;
      what = "inf_in_C";
      break;
    case 7:
      L.lo(i) = nan;
      what = "nan_lo";
      break;
    case 8:
      L.hi(i) = nan;
      what = "nan_hi";
      break;
    case 9:
      L.lo(i) = 1.0;
      L.hi(i) = 1.0 - 1e-3 - r.u();
      what = "lo_gt_hi";
      break;
    case 10:
      if (r.p(0.5))
        L.lo(i) = 1e20;
      else
        L.hi(i) = -1e20;
      what = "lo_plus_inf_or_hi_minus_inf";
      break;
    case 11:
      L.wi(i) = r.p(0.5) ? 0.0 : -2.0;
      what = "bad_slack_weight";
      break;
    default:
      L.C(i, j) = -2e151;
      what = "huge_in_C";
      break;  // (a bound >= 1e20 is just absent)
  }
  return true;
}

AdversarialCase quadruped_case(std::uint64_t seed, Gen& r) {
  AdversarialCase c;
  c.seed = seed;
  c.quadruped = true;
  hqp::Stack<double, 30, 4, 48, 44> s;
  QuadrupedGenerator qg(static_cast<std::uint32_t>(seed % 1000003u) + 1u);
  QuadrupedData data;
  qg.data(r.u() * 10.0, data);
  QuadrupedGenerator::fill(data, s);
  c.stack = from_stack(s);
  const int caps[] = {0, 1, 2, 3, 4, 6, 8, 12, 20, 30};
  c.max_qp_iterations = caps[r.i(0, 9)];
  c.warm_start = r.p(0.5);
  if (c.warm_start && r.p(0.5)) {  // the previous control cycle
    QuadrupedData prev;
    qg.data(r.u() * 10.0, prev);
    QuadrupedGenerator::fill(prev, s);
    c.prelude.push_back(from_stack(s));
  }
  // Level 1 can be met exactly: any friction-cone force with f_z >= 5 and tau = 0 gives the
  // 18 rows M u_dot = J' f - h (M invertible) one u_dot, meeting dynamics and torque limits.
  c.level0_feasible = true;
  c.features = "quadruped";
  return c;
}

}  // namespace

AdversarialCase make_case(std::uint64_t seed) {
  Gen r(seed);
  if (r.p(0.03)) return quadruped_case(seed, r);
  AdversarialCase c;
  c.seed = seed;
  const int n = r.p(0.6) ? r.i(1, 5) : r.i(6, 12);
  const int levels = r.p(0.02) ? 0 : r.i(1, 6);
  Builder b{r, n, Eigen::VectorXd(n), {}, r.p(0.15), r.p(0.15), false, false, false, {}};
  for (int j = 0; j < n; ++j) b.x0(j) = r.g();
  c.stack.n = n;
  c.level0_feasible = r.p(0.6);
  const int conflicting_level = r.p(0.3) ? r.i(1, 6) : -1;
  int total_eq = 0, total_in = 0;
  for (int p = 0; p < levels; ++p) {
    DenseLevel L = empty_level(n);
    const bool empty = r.p(0.08);
    const int me = empty ? 0 : r.i(0, r.p(0.3) ? n + 2 : 3);
    const int mi = empty ? 0 : r.i(0, r.p(0.3) ? 6 : 3);
    const bool near0 = b.near_dependent;
    for (int i = 0; i < me && total_eq < 100; ++i, ++total_eq) b.equality(L, p == 0 && c.level0_feasible);
    Eigen::VectorXd center = b.x0;
    if (p == conflicting_level) {  // boxes around another point: fights the levels above
      for (int j = 0; j < n; ++j) center(j) += 2.0 * r.g();
      b.note("conflicting_level");
    }
    for (int i = 0; i < mi && total_in < 44; ++i) {
      b.inequality(L, p == 0 && c.level0_feasible, center);
      total_in = c.stack.total_in() + static_cast<int>(L.C.rows());
    }
    if (empty) b.note("empty_level");
    // A near-dependent row (sine to the other rows below rank_tolerance) counts as dependent:
    // the solver meets the stack with that row projected onto the span, not the raw one
    // (README, Limits), so level 0 is no longer exactly feasible in its terms.
    if (p == 0 && b.near_dependent && !near0) c.level0_feasible = false;
    c.stack.levels.push_back(L);
    total_in = c.stack.total_in();
  }
  if (levels == 0) b.note("no_levels");
  // variables scaled 10^±3 (the same problem in y = D^-1 x)
  bool wild = b.wild_scale;
  if (r.p(0.08)) {
    Eigen::VectorXd D(n);
    for (int j = 0; j < n; ++j) D(j) = r.pow10(-3, 3);
    for (DenseLevel& L : c.stack.levels) {
      for (int i = 0; i < L.A.rows(); ++i) L.A.row(i) = L.A.row(i).cwiseProduct(D.transpose());
      for (int i = 0; i < L.C.rows(); ++i) L.C.row(i) = L.C.row(i).cwiseProduct(D.transpose());
    }
    wild = true;
    b.note("variable_scale");
  }
  if (r.p(0.05)) {  // the whole stack scaled
    const double s = r.p(0.5) ? r.pow10(6, 8) : r.pow10(-8, -6);
    for (DenseLevel& L : c.stack.levels) {
      L.A *= s;
      L.b *= s;
      L.C *= s;
      for (int i = 0; i < L.C.rows(); ++i) {
        if (L.lo(i) > -kInf) L.lo(i) *= s;
        if (L.hi(i) < kInf) L.hi(i) *= s;
      }
    }
    wild = true;
    b.note("stack_scale");
  }
  // settings
  if (r.p(0.25)) {
    const int caps[] = {1, 2, 3, 4, 5, 8, 12, 20};
    c.max_qp_iterations = caps[r.i(0, 7)];
    b.note("iteration_cap");
  }
  c.warm_start = r.p(0.8);
  const double reg = r.u();
  c.slack_regularization = reg < 0.85 ? 1e-9 : (reg < 0.95 ? 0.0 : 1e-6);
  if (reg >= 0.85) b.note(reg < 0.95 ? "no_regularization" : "regularization_1e-6");
  // garbage warm starts
  if (c.warm_start && r.p(0.45)) {
    const int cnt = r.i(1, 3);
    for (int k = 0; k < cnt; ++k) {
      const double kind = r.u();
      if (kind < 0.5) {
        c.prelude.push_back(same_shape_random(c.stack, r));
        b.note("warm_from_other_stack");
      } else if (kind < 0.8) {
        c.prelude.push_back(perturbed(c.stack, r));
        b.note("warm_from_perturbed");
      } else {
        DenseStack bad = c.stack;
        std::string what;
        if (plant_invalid(bad, r, what)) {
          c.prelude.push_back(bad);
          b.note("warm_after_invalid");
        }
      }
    }
  }
  // planted invalid input
  if (r.p(0.04)) {
    std::string what;
    if (plant_invalid(c.stack, r, what)) {
      c.expect_invalid = true;
      b.note(what.c_str());
    }
  }
  // rows whose norms are more than 1e4 apart (duplicates scaled 1e3 twice, say) are "scaled"
  // too: one level's optimum then carries the small rows' share below 1e-8 of its terms
  double rmin = 0.0, rmax = 0.0;
  for (const DenseLevel& L : c.stack.levels) {
    for (int i = 0; i < L.A.rows() + L.C.rows(); ++i) {
      const double nr = i < L.A.rows() ? L.A.row(i).norm() : L.C.row(i - L.A.rows()).norm();
      if (!(nr > 0.0) || !std::isfinite(nr)) continue;
      rmin = rmin == 0.0 ? nr : std::min(rmin, nr);
      rmax = std::max(rmax, nr);
    }
  }
  if (rmin > 0.0 && rmax > 1e4 * rmin) {
    wild = true;
    b.note("row_norms_1e4_apart");
  }
  c.scaled = wild;
  c.near_dependent = b.near_dependent;
  c.well_posed = !c.expect_invalid && !b.near_dependent && !wild && !b.tiny_box && n <= 5 && c.stack.total_in() <= 6 &&
                 c.stack.levels.size() >= 1;
  c.features = b.features;
  return c;
}

}  // namespace hqpctl::test
