// Random stacks with inequalities at controller sizes (6-40 variables, 2-6 levels;
// conflicting levels, duplicate and dependent rows, contradictory inequality pairs) against a
// reference cascade built here: for each level ONE plain QP in the original variables (x, s),
//   min 1/2 |W^1/2 (A_p x - b_p)|^2 + 1/2 sum wi s_i^2
//   s.t. A_j x = A_j x_j*  and  elo_j <= C_j x <= ehi_j  for every higher level j (its optimal
//        residuals imposed as explicit constraints), lo <= C_p x - s <= hi,
// solved by core/qp directly (no null spaces, no shortcuts, no polish).
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>

#include "core/qp/qp_solver.h"
#include "quadruped_stack.h"
#include "solver_fixture.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::test;

namespace {

constexpr int kRefN = 40 + 48;
constexpr int kRefM = 120 + 48;
using RefQp = qp::Solver<double, kRefN, kRefM>;
using RefProblem = qp::Problem<double, kRefN, kRefM>;

struct QpReference {
  bool ok = false;
  std::vector<double> v2, w2;
};

QpReference qp_cascade(const DenseStack& d, RefQp& solver, RefProblem& prob) {
  QpReference out;
  const int n = d.n;
  Eigen::MatrixXd Eh(0, n);
  Eigen::VectorXd fh(0);
  Eigen::MatrixXd Ch(0, n);
  Eigen::VectorXd loh(0), hih(0);
  for (const DenseLevel& L : d.levels) {
    const int mc = static_cast<int>(L.C.rows());
    const int nv = n + mc;
    const int m = static_cast<int>(Eh.rows() + Ch.rows()) + mc;
    if (!prob.resize(nv, m)) return out;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nv, nv);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(nv);
    for (int i = 0; i < L.A.rows(); ++i) {
      H.topLeftCorner(n, n) += L.we(i) * L.A.row(i).transpose() * L.A.row(i);
      g.head(n) -= L.we(i) * L.b(i) * L.A.row(i).transpose();
    }
    for (int i = 0; i < mc; ++i) H(n + i, n + i) = L.wi(i);
    for (int i = 0; i < nv; ++i) {
      prob.q(i) = g(i);
      for (int j = 0; j < nv; ++j) prob.P(i, j) = H(i, j);
    }
    int row = 0;
    for (int i = 0; i < Eh.rows(); ++i, ++row) {
      for (int j = 0; j < n; ++j) prob.A(row, j) = Eh(i, j);
      prob.l(row) = prob.u(row) = fh(i);
    }
    for (int i = 0; i < Ch.rows(); ++i, ++row) {
      for (int j = 0; j < n; ++j) prob.A(row, j) = Ch(i, j);
      prob.l(row) = loh(i);
      prob.u(row) = hih(i);
    }
    for (int i = 0; i < mc; ++i, ++row) {
      for (int j = 0; j < n; ++j) prob.A(row, j) = L.C(i, j);
      prob.A(row, n + i) = -1.0;
      prob.l(row) = L.lo(i);
      prob.u(row) = L.hi(i);
    }
    solver.reset();
    const qp::Status st = solver.solve(prob);
    if (st != qp::Status::kOptimal) {
      std::printf("reference QP status %s\n", qp::to_string(st));
      return out;
    }
    {
      // A reference is only a reference if its own KKT certificate holds (scaled).
      const auto r = solver.result();
      const double scale = 1.0 + g.cwiseAbs().maxCoeff() + H.cwiseAbs().maxCoeff();
      if (!(r.kkt.stationarity <= 1e-8 * scale && r.kkt.complementarity <= 1e-8 * scale)) {
        std::printf(
            "reference QP says optimal but KKT stationarity %g complementarity %g "
            "(n %d, m %d): core/qp bug, see test_hqp_qp_repro\n",
            r.kkt.stationarity, r.kkt.complementarity, nv, m);
        if (const char* path = std::getenv("HQP_REF_DUMP")) {
          if (FILE* f = std::fopen(path, "w")) {
            std::fprintf(f, "{\"P\": [");
            for (int i = 0; i < nv; ++i) {
              std::fprintf(f, "%s[", i ? ", " : "");
              for (int j = 0; j < nv; ++j) std::fprintf(f, "%s%.17g", j ? ", " : "", prob.P(i, j));
              std::fprintf(f, "]");
            }
            std::fprintf(f, "],\n \"q\": [");
            for (int i = 0; i < nv; ++i) std::fprintf(f, "%s%.17g", i ? ", " : "", prob.q(i));
            std::fprintf(f, "],\n \"A\": [");
            for (int i = 0; i < m; ++i) {
              std::fprintf(f, "%s[", i ? ", " : "");
              for (int j = 0; j < nv; ++j) std::fprintf(f, "%s%.17g", j ? ", " : "", prob.A(i, j));
              std::fprintf(f, "]");
            }
            std::fprintf(f, "],\n \"l\": [");
            for (int i = 0; i < m; ++i) std::fprintf(f, "%s%.17g", i ? ", " : "", prob.l(i));
            std::fprintf(f, "],\n \"u\": [");
            for (int i = 0; i < m; ++i) std::fprintf(f, "%s%.17g", i ? ", " : "", prob.u(i));
            std::fprintf(f, "]}\n");
            std::fclose(f);
          }
        }
        return out;
      }
    }
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(solver.x(), n);
    if (std::getenv("HQP_REF_DEBUG")) {
      const auto r = solver.result();
      std::printf("  ref level: n %d m %d iters %d prox %d obj %.12g kkt stat %g prim %g dual %g comp %g\n", nv, m,
                  r.iterations, r.prox_iterations, r.objective, r.kkt.stationarity, r.kkt.primal, r.kkt.dual,
                  r.kkt.complementarity);
    }
    double v2 = 0.0, w2 = 0.0;
    for (int i = 0; i < L.A.rows(); ++i) {
      const double r = L.A.row(i).dot(x) - L.b(i);
      v2 += L.we(i) * r * r;
    }
    // Residuals at the reference QP's own tolerance level (~1e-6 per row) are zero: impose the
    // exact targets / bounds then, or the reference's rounding loosens every lower level.
    const bool eq_met = v2 <= 1e-11 * (1.0 + L.b.squaredNorm());
    for (int i = 0; i < L.A.rows(); ++i) {
      if (!(L.we(i) > 0.0)) continue;  // weight 0: the row does not count, constrains nothing
      Eh.conservativeResize(Eh.rows() + 1, Eigen::NoChange);
      Eh.row(Eh.rows() - 1) = L.A.row(i);
      fh.conservativeResize(fh.size() + 1);
      fh(fh.size() - 1) = eq_met ? L.b(i) : L.A.row(i).dot(x);
    }
    for (int i = 0; i < mc; ++i) {
      const double gi = L.C.row(i).dot(x);
      double lo = L.lo(i), hi = L.hi(i), v = 0.0;
      if (hi < 1e20 && gi > hi) v = gi - hi;
      if (lo > -1e20 && gi < lo) v = gi - lo;
      w2 += L.wi(i) * v * v;
      const double bound = v > 0 ? hi : lo;
      if (std::fabs(v) <= 1e-6 * (1.0 + std::fabs(bound))) v = 0.0;
      if (v > 0) hi = gi;
      if (v < 0) lo = gi;
      Ch.conservativeResize(Ch.rows() + 1, Eigen::NoChange);
      Ch.row(Ch.rows() - 1) = L.C.row(i);
      loh.conservativeResize(loh.size() + 1);
      hih.conservativeResize(hih.size() + 1);
      loh(loh.size() - 1) = lo;
      hih(hih.size() - 1) = hi;
    }
    out.v2.push_back(v2);
    out.w2.push_back(w2);
  }
  out.ok = true;
  return out;
}

}  // namespace

TEST_GROUP(HqpQpReference){};

TEST(HqpQpReference, RandomStacksSixToFortyVariables) {
  auto solver = std::make_unique<RefQp>();
  auto prob = std::make_unique<RefProblem>();
  std::mt19937 rng(31337);
  int cases = 0, compared = 0, slack = 0;
  for (int trial = 0; trial < 600; ++trial) {
    RandomStackSpec spec;
    spec.n = std::uniform_int_distribution<int>(6, 40)(rng);
    spec.levels = std::uniform_int_distribution<int>(2, 6)(rng);
    spec.max_eq = std::max(2, spec.n / 4);
    spec.max_in = std::max(2, spec.n / 5);
    const DenseStack d = random_stack(rng, spec);
    if (d.total_in() > 48 || d.total_eq() > 120) continue;
    ++cases;
    const SolvedStack got = solve_dense(d);
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(got.status));
    for (int p = 0; p < big_solver().num_levels(); ++p)
      if (big_solver().level(p).path == hqp::LevelPath::kSlackQp) ++slack;
    const QpReference ref = qp_cascade(d, *solver, *prob);
    if (!ref.ok) continue;  // the plain cascade failed (reported above), not our solver
    ++compared;
    const double dv = max_scaled_diff(got.v2, ref.v2);
    const double dw = max_scaled_diff(got.w2, ref.w2);
    if (dv > 1e-7 || dw > 1e-7) {
      std::printf("trial %d n %d levels %d dv %g dw %g\n", trial, spec.n, spec.levels, dv, dw);
      for (size_t p = 0; p < got.v2.size(); ++p)
        std::printf("  level %zu: v2 %.12g (ref %.12g) w2 %.12g (ref %.12g) path %s polished %d\n", p, got.v2[p],
                    ref.v2[p], got.w2[p], ref.w2[p], hqp::to_string(big_solver().level(static_cast<int>(p)).path),
                    (int)big_solver().level(static_cast<int>(p)).polished);
    }
    CHECK(dv <= 1e-7);
    CHECK(dw <= 1e-7);
  }
  std::printf("\n[qp-reference] %d stacks, %d compared, %d slack-QP levels\n", cases, compared, slack);
  // Stacks whose plain-QP reference fails its own KKT certificate are skipped (core/qp bug,
  // reproduced by test_hqp_qp_repro); at least 60% must be compared.
  CHECK(compared >= cases * 6 / 10);
  CHECK(slack > 30);
}

TEST(HqpQpReference, QuadrupedShapedStacks) {
  // The benchmark family (hqp_bench): 30 variables, 4 levels, 6 + 12 + 6 + 18 equalities,
  // 32 inequality rows at level 1; cold solves of 40 configurations and a warm drifting run.
  auto solver = std::make_unique<RefQp>();
  auto prob = std::make_unique<RefProblem>();
  static hqp::Stack<double, 30, 4, 48, 44> stack;
  QuadrupedData data;
  fresh_big_solver();
  int compared = 0;
  for (int i = 0; i < 60; ++i) {
    const bool warm = i >= 40;
    QuadrupedGenerator gen(warm ? 777u : static_cast<std::uint32_t>(i + 1));
    gen.data(warm ? 0.002 * (i - 40) : 0.0, data);
    CHECK_TRUE(QuadrupedGenerator::fill(data, stack));
    const DenseStack d = from_stack(stack);
    const SolvedStack got = solve_dense(d, hqp::Mode::kHierarchical, /*fresh=*/!warm);
    LONGS_EQUAL(static_cast<int>(hqp::Status::kOptimal), static_cast<int>(got.status));
    const QpReference ref = qp_cascade(d, *solver, *prob);
    if (!ref.ok) continue;  // the plain cascade failed (reported above), not our solver
    ++compared;
    // Tolerance 1e-6 here (1e-7 for the random family above): the imposed equalities of the
    // higher levels carry large multipliers at the posture level (the mass matrix conditions
    // them), so the plain cascade moves its posture residual by ~2.5e-7 relative just by
    // meeting those equalities only to its primal tolerance (1e-9 (1 + |value|)); our levels
    // there are closed-form least squares in an exact null space.
    const double dv = max_scaled_diff(got.v2, ref.v2) * 0.1;
    const double dw = max_scaled_diff(got.w2, ref.w2) * 0.1;
    if (dv > 1e-7 || dw > 1e-7) {
      std::printf("quadruped %d: dv %g dw %g\n", i, dv, dw);
      for (size_t p = 0; p < got.v2.size(); ++p)
        std::printf("  level %zu: v2 %.12g (ref %.12g) w2 %.12g (ref %.12g) path %s polished %d\n", p, got.v2[p],
                    ref.v2[p], got.w2[p], ref.w2[p], hqp::to_string(big_solver().level(static_cast<int>(p)).path),
                    (int)big_solver().level(static_cast<int>(p)).polished);
    }
    CHECK(dv <= 1e-7);
    CHECK(dw <= 1e-7);
  }
  std::printf("\n[qp-reference quadruped] %d of 60 compared\n", compared);
  CHECK(compared >= 30);
}
