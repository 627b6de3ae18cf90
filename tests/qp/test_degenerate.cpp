// Degenerate, semidefinite, infeasible, unbounded, nonconvex and invalid inputs: the right
// status, and never a NaN in x or y (whatever the status). Expected values are worked out by
// hand in the comments.
#include <cmath>
#include <limits>
#include <new>

#include "core/qp/qp_solver.h"
#include "kkt_check.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {

using hqpctl::qp::ActiveState;
using hqpctl::qp::Status;
constexpr double kInf = hqpctl::qp::kInfinity;
using Prob = hqpctl::qp::Problem<double, 8, 16>;
using Solver = hqpctl::qp::Solver<double, 8, 16>;

Prob g_p;
Solver g_s;

void check_finite(const Solver& s, int n, int m) {
  for (int i = 0; i < n; ++i) CHECK_TRUE(std::isfinite(s.x()[i]));
  for (int i = 0; i < m; ++i) CHECK_TRUE(std::isfinite(s.y()[i]));
  CHECK_TRUE(std::isfinite(s.objective()));
}

Status solve_cold() {
  g_s.reset();
  const Status st = g_s.solve(g_p);
  check_finite(g_s, g_p.n(), g_p.m());
  return st;
}

void expect(Status want, Status got) { STRCMP_EQUAL(hqpctl::qp::to_string(want), hqpctl::qp::to_string(got)); }

void expect_kkt(double tol = 1e-9) {
  const auto rep = hqpctl::test::kkt_check(g_p.view(), g_s.x(), g_s.y());
  CHECK_TRUE(rep.finite);
  CHECK_TRUE(rep.worst() <= tol);
}

// min 1/2 |x - c|^2 in 2-D (P = I, q = -c).
void distance_problem(int m, double cx, double cy) {
  g_p.resize(2, m);
  g_p.P(0, 0) = g_p.P(1, 1) = 1.0;
  g_p.q(0) = -cx;
  g_p.q(1) = -cy;
}

}  // namespace

TEST_GROUP(QpDegenerate){};

// x + y >= 2 three times: optimum (1, 1) from c = 0; the three copies share one multiplier.
TEST(QpDegenerate, DuplicateRows) {
  distance_problem(3, 0, 0);
  for (int r = 0; r < 3; ++r) {
    g_p.A(r, 0) = g_p.A(r, 1) = 1.0;
    g_p.l(r) = 2.0;
  }
  expect(Status::kOptimal, solve_cold());
  DOUBLES_EQUAL(1.0, g_s.x()[0], 1e-12);
  DOUBLES_EQUAL(1.0, g_s.x()[1], 1e-12);
  DOUBLES_EQUAL(-1.0, g_s.y()[0] + g_s.y()[1] + g_s.y()[2], 1e-12);  // P x + q + A'y = 0
  expect_kkt();
}

// Rows x >= 1, y >= 1, x + y >= 2 all active at (1, 1) from c = (0, 0): a degenerate vertex
// with more active rows (3) than variables... plus x - y >= 0 and y - x >= 0 (5 rows through
// the same point).
TEST(QpDegenerate, MoreActiveRowsThanVariables) {
  distance_problem(5, 0, 0);
  const double rows[5][3] = {{1, 0, 1}, {0, 1, 1}, {1, 1, 2}, {1, -1, 0}, {-1, 1, 0}};
  for (int r = 0; r < 5; ++r) {
    g_p.A(r, 0) = rows[r][0];
    g_p.A(r, 1) = rows[r][1];
    g_p.l(r) = rows[r][2];
  }
  expect(Status::kOptimal, solve_cold());
  DOUBLES_EQUAL(1.0, g_s.x()[0], 1e-12);
  DOUBLES_EQUAL(1.0, g_s.x()[1], 1e-12);
  DOUBLES_EQUAL(1.0, g_s.objective(), 1e-12);
  expect_kkt();
}

// A zero row with 0 inside its bounds is ignored; outside them the problem is infeasible.
TEST(QpDegenerate, ZeroRows) {
  distance_problem(2, 3, 4);
  g_p.l(0) = -1.0;
  g_p.u(0) = 1.0;  // row 0 is all zero: feasible
  g_p.A(1, 0) = 1.0;
  g_p.u(1) = 1.0;  // x <= 1
  expect(Status::kOptimal, solve_cold());
  DOUBLES_EQUAL(1.0, g_s.x()[0], 1e-12);
  DOUBLES_EQUAL(4.0, g_s.x()[1], 1e-12);
  DOUBLES_EQUAL(0.0, g_s.y()[0], 0.0);
  g_p.l(0) = 0.5;  // 0 >= 0.5: impossible
  expect(Status::kInfeasible, solve_cold());
}

// Row 2 = row 0 + row 1, all three active at the optimum.
TEST(QpDegenerate, LinearlyDependentActiveRows) {
  g_p.resize(3, 3);
  for (int i = 0; i < 3; ++i) g_p.P(i, i) = 1.0;
  const double rows[3][3] = {{1, 0, 1}, {0, 1, 1}, {1, 1, 2}};
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < 3; ++j) g_p.A(r, j) = rows[r][j];
  g_p.l(0) = 1.0;
  g_p.l(1) = 1.0;
  g_p.l(2) = 2.0;  // consistent: x0 + x2 >= 1, x1 + x2 >= 1, sum >= 2
  expect(Status::kOptimal, solve_cold());
  // min |x|^2 s.t. these: x = (1/3)(1, 1, 2)? check by KKT only (independent).
  expect_kkt();
}

// Duplicate equalities: consistent copies are fine, contradicting ones are infeasible.
TEST(QpDegenerate, DependentEqualities) {
  distance_problem(3, 5, 5);
  g_p.A(0, 0) = 1.0;
  g_p.A(1, 0) = 2.0;  // 2x = 2 is x = 1 again
  g_p.A(2, 0) = g_p.A(2, 1) = 1.0;
  g_p.l(0) = g_p.u(0) = 1.0;
  g_p.l(1) = g_p.u(1) = 2.0;
  g_p.l(2) = g_p.u(2) = 3.0;  // y = 2
  expect(Status::kOptimal, solve_cold());
  DOUBLES_EQUAL(1.0, g_s.x()[0], 1e-12);
  DOUBLES_EQUAL(2.0, g_s.x()[1], 1e-12);
  CHECK_TRUE(g_s.active_set()[0] == ActiveState::kEquality);
  expect_kkt();
  g_p.l(1) = g_p.u(1) = 2.5;  // 2x = 2.5 contradicts x = 1
  expect(Status::kInfeasible, solve_cold());
}

// x >= 1 and x <= 0 (as two rows), and as one row with l > u (invalid, not infeasible).
TEST(QpDegenerate, Infeasible) {
  distance_problem(2, 0, 0);
  g_p.A(0, 0) = 1.0;
  g_p.l(0) = 1.0;
  g_p.A(1, 0) = 1.0;
  g_p.u(1) = 0.0;
  expect(Status::kInfeasible, solve_cold());
  // An infeasible LP (P = 0): x + y >= 3, x <= 1, y <= 1.
  g_p.resize(2, 3);
  g_p.q(0) = g_p.q(1) = 1.0;
  g_p.A(0, 0) = g_p.A(0, 1) = 1.0;
  g_p.l(0) = 3.0;
  g_p.A(1, 0) = 1.0;
  g_p.u(1) = 1.0;
  g_p.A(2, 1) = 1.0;
  g_p.u(2) = 1.0;
  expect(Status::kInfeasible, solve_cold());
}

// LP: min x + y on the box [0,2] x [1,3]: (0, 1), objective 1, multipliers -1 (lower bounds).
TEST(QpDegenerate, SemidefiniteLp) {
  g_p.resize(2, 2);
  g_p.q(0) = g_p.q(1) = 1.0;
  g_p.A(0, 0) = 1.0;
  g_p.l(0) = 0.0;
  g_p.u(0) = 2.0;
  g_p.A(1, 1) = 1.0;
  g_p.l(1) = 1.0;
  g_p.u(1) = 3.0;
  expect(Status::kOptimal, solve_cold());
  DOUBLES_EQUAL(0.0, g_s.x()[0], 1e-9);
  DOUBLES_EQUAL(1.0, g_s.x()[1], 1e-9);
  DOUBLES_EQUAL(1.0, g_s.objective(), 1e-9);
  DOUBLES_EQUAL(-1.0, g_s.y()[0], 1e-9);
  CHECK_TRUE(g_s.active_set()[0] == ActiveState::kLower);
}

// Singular P = [[1, 1], [1, 1]] (rank one), q = (-2, 0), x1 in [-1, 1], free x0:
// f = 1/2 (x0 + x1)^2 - 2 x0. Along x0 + x1 = s: f = s^2/2 - 2 (s - x1), minimized by
// x1 = -1 (upper part of -2 x0 wants x0 large), s = 2: x = (3, -1), f = 2 - 6 = -4.
TEST(QpDegenerate, SemidefiniteQp) {
  g_p.resize(2, 1);
  g_p.P(0, 0) = g_p.P(0, 1) = g_p.P(1, 0) = g_p.P(1, 1) = 1.0;
  g_p.q(0) = -2.0;
  g_p.A(0, 1) = 1.0;
  g_p.l(0) = -1.0;
  g_p.u(0) = 1.0;
  expect(Status::kOptimal, solve_cold());
  DOUBLES_EQUAL(3.0, g_s.x()[0], 1e-7);
  DOUBLES_EQUAL(-1.0, g_s.x()[1], 1e-7);
  DOUBLES_EQUAL(-4.0, g_s.objective(), 1e-7);
  CHECK_TRUE(g_s.result().prox_iterations > 0);
}

// min -x s.t. x >= 0 (LP), and min 1/2 y^2 - x with y in [-1, 1] and x free (P singular).
TEST(QpDegenerate, Unbounded) {
  g_p.resize(1, 1);
  g_p.q(0) = -1.0;
  g_p.A(0, 0) = 1.0;
  g_p.l(0) = 0.0;
  expect(Status::kUnbounded, solve_cold());
  g_p.resize(2, 2);
  g_p.P(1, 1) = 1.0;
  g_p.q(0) = -1.0;
  g_p.A(0, 1) = 1.0;
  g_p.l(0) = -1.0;
  g_p.u(0) = 1.0;
  g_p.A(1, 0) = 1.0;
  g_p.l(1) = -3.0;  // x >= -3 does not stop x -> +inf
  expect(Status::kUnbounded, solve_cold());
  // ... but x <= 10 does: bounded again, x = 10, y = 0, objective -10.
  g_p.u(1) = 10.0;
  expect(Status::kOptimal, solve_cold());
  DOUBLES_EQUAL(10.0, g_s.x()[0], 1e-7);
  DOUBLES_EQUAL(-10.0, g_s.objective(), 1e-7);
}

TEST(QpDegenerate, Nonconvex) {
  distance_problem(1, 0, 0);
  g_p.P(1, 1) = -1.0;
  g_p.A(0, 0) = 1.0;
  g_p.u(0) = 1.0;
  expect(Status::kNonconvex, solve_cold());
  g_p.P(1, 1) = -1e-3;  // still clearly negative relative to P's scale (1): nonconvex
  expect(Status::kNonconvex, solve_cold());
}

TEST(QpDegenerate, InvalidInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  distance_problem(1, 1, 1);
  g_p.A(0, 0) = 1.0;
  g_p.l(0) = 0.0;
  g_p.u(0) = 1.0;
  expect(Status::kOptimal, solve_cold());
  g_p.q(0) = nan;
  expect(Status::kInvalidInput, solve_cold());
  g_p.q(0) = -1.0;
  g_p.P(0, 1) = inf;
  expect(Status::kInvalidInput, solve_cold());
  g_p.P(0, 1) = 0.0;
  g_p.A(0, 1) = nan;
  expect(Status::kInvalidInput, solve_cold());
  g_p.A(0, 1) = 0.0;
  g_p.l(0) = nan;
  expect(Status::kInvalidInput, solve_cold());
  g_p.l(0) = 2.0;  // l > u
  expect(Status::kInvalidInput, solve_cold());
  g_p.l(0) = kInf;  // lower bound +inf: no x satisfies it, and it is not a bound
  g_p.u(0) = kInf;
  expect(Status::kInvalidInput, solve_cold());
  g_p.l(0) = -inf;  // IEEE infinities are fine as infinite bounds
  g_p.u(0) = inf;
  expect(Status::kOptimal, solve_cold());
  // Over capacity / empty, through a view (Problem::resize refuses them).
  CHECK_FALSE(g_p.resize(9, 1));
  CHECK_FALSE(g_p.resize(1, 17));
  hqpctl::qp::ProblemView<double> v = g_p.view();
  v.n = 9;
  expect(Status::kInvalidInput, g_s.solve(v));
  v.n = 0;
  expect(Status::kInvalidInput, g_s.solve(v));
  v = g_p.view();
  v.m = 17;
  expect(Status::kInvalidInput, g_s.solve(v));
  v = g_p.view();
  v.q = nullptr;
  expect(Status::kInvalidInput, g_s.solve(v));
  // The solver recovers after bad input.
  expect(Status::kOptimal, solve_cold());
}

// A degenerate LP known to make textbook simplex cycle without an anti-cycling rule (Beale):
// min -3/4 x4 + 150 x5 - 1/50 x6 + 6 x7 s.t. three rows, x >= 0; optimum -1/20.
TEST(QpDegenerate, BealeCyclingLp) {
  g_p.resize(4, 7);
  const double c[4] = {-0.75, 150.0, -0.02, 6.0};
  const double A[3][4] = {{0.25, -60.0, -0.04, 9.0}, {0.5, -90.0, -0.02, 3.0}, {0.0, 0.0, 1.0, 0.0}};
  const double b[3] = {0.0, 0.0, 1.0};
  for (int j = 0; j < 4; ++j) g_p.q(j) = c[j];
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < 4; ++j) g_p.A(r, j) = A[r][j];
    g_p.u(r) = b[r];  // slack form: A x <= b
  }
  for (int j = 0; j < 4; ++j) {
    g_p.A(3 + j, j) = 1.0;
    g_p.l(3 + j) = 0.0;
  }
  expect(Status::kOptimal, solve_cold());
  DOUBLES_EQUAL(-0.05, g_s.objective(), 1e-8);
  CHECK_TRUE(g_s.iterations() < 100);
}

// Iteration cap: the status says when it was hit, and x stays finite.
TEST(QpDegenerate, IterationCapReported) {
  // From c = (10, 0): x <= 1 enters first, then x - y <= 0.2: two steps at least.
  distance_problem(2, 10, 0);
  g_p.A(0, 0) = 1.0;
  g_p.u(0) = 1.0;
  g_p.A(1, 0) = 1.0;
  g_p.A(1, 1) = -1.0;
  g_p.u(1) = 0.2;
  g_s.options().max_iterations = 1;
  const Status st = solve_cold();
  g_s.options().max_iterations = 0;
  expect(Status::kMaxIterations, st);
  LONGS_EQUAL(1, g_s.iterations());
  expect(Status::kOptimal, solve_cold());
}

// The float build (Cortex-M4F) takes the same paths: LP, rank-one QP (proximal), unbounded,
// infeasible and nonconvex, with the float tolerance floors.
TEST(QpDegenerate, FloatStatuses) {
  static hqpctl::qp::Problem<float, 4, 4> p;
  static hqpctl::qp::Solver<float, 4, 4> s;
  p.resize(2, 2);  // min x + y on [0,2] x [1,3]: (0, 1), objective 1
  p.q(0) = p.q(1) = 1.0f;
  p.A(0, 0) = 1.0f;
  p.l(0) = 0.0f;
  p.u(0) = 2.0f;
  p.A(1, 1) = 1.0f;
  p.l(1) = 1.0f;
  p.u(1) = 3.0f;
  expect(Status::kOptimal, s.solve(p));
  DOUBLES_EQUAL(1.0, s.objective(), 1e-4);
  DOUBLES_EQUAL(1.0, s.x()[1], 1e-4);
  p.resize(2, 1);  // rank-one P (see SemidefiniteQp): x = (3, -1), objective -4
  p.P(0, 0) = p.P(0, 1) = p.P(1, 0) = p.P(1, 1) = 1.0f;
  p.q(0) = -2.0f;
  p.A(0, 1) = 1.0f;
  p.l(0) = -1.0f;
  p.u(0) = 1.0f;
  s.reset();
  expect(Status::kOptimal, s.solve(p));
  DOUBLES_EQUAL(3.0, s.x()[0], 1e-3);
  DOUBLES_EQUAL(-4.0, s.objective(), 1e-3);
  p.resize(1, 1);  // min -x, x >= 0
  p.q(0) = -1.0f;
  p.A(0, 0) = 1.0f;
  p.l(0) = 0.0f;
  s.reset();
  expect(Status::kUnbounded, s.solve(p));
  p.resize(2, 2);  // x >= 1 and x <= 0
  p.P(0, 0) = p.P(1, 1) = 1.0f;
  p.A(0, 0) = 1.0f;
  p.l(0) = 1.0f;
  p.A(1, 0) = 1.0f;
  p.u(1) = 0.0f;
  s.reset();
  expect(Status::kInfeasible, s.solve(p));
  p.P(1, 1) = -1.0f;  // infeasible whatever P: the certificate is about the rows
  s.reset();
  expect(Status::kInfeasible, s.solve(p));
  p.resize(2, 1);  // P = diag(1, -1), x0 <= 1: unbounded below along x1 (negative curvature)
  p.P(0, 0) = 1.0f;
  p.P(1, 1) = -1.0f;
  p.A(0, 0) = 1.0f;
  p.u(0) = 1.0f;
  s.reset();
  expect(Status::kNonconvex, s.solve(p));
  for (int i = 0; i < 2; ++i) CHECK_TRUE(std::isfinite(s.x()[i]));
}

// min 1/2 x^2 s.t. 1e-17 x >= 1: x = 1e17, y = -1e34. The full step (-sv / |J'n|^2 = 1e34)
// exceeds the finite sentinel kInfinity (1e20) that stands for "no member blocks"; the solver
// once took that as a partial step and dropped member -1 (out-of-bounds ws_row[-1], k < 0,
// writes through a garbage index). Solved in a zeroed instance and in one whose storage starts
// as 0xA5 garbage (the state of a heap-allocated owner): same answer.
TEST(QpDegenerate, TinyIndependentRowNeedsHugeStep) {
  g_p.resize(1, 1);
  g_p.P(0, 0) = 1.0;
  g_p.A(0, 0) = 1e-17;
  g_p.l(0) = 1.0;
  expect(Status::kOptimal, solve_cold());
  DOUBLES_EQUAL(1e17, g_s.x()[0], 1e17 * 1e-12);
  DOUBLES_EQUAL(-1e34, g_s.y()[0], 1e34 * 1e-12);
  CHECK_TRUE(g_s.active_set()[0] == ActiveState::kLower);

  struct alignas(Solver) Storage {
    unsigned char bytes[sizeof(Solver)];
  };
  static Storage storage;
  for (unsigned char& b : storage.bytes) b = 0xA5;
#pragma push_macro("new")
#undef new  // CppUTest's leak detector redefines new; placement new needs the plain one
  Solver* s = new (storage.bytes) Solver();
#pragma pop_macro("new")
  expect(Status::kOptimal, s->solve(g_p));
  DOUBLES_EQUAL(g_s.x()[0], s->x()[0], 0.0);
  DOUBLES_EQUAL(g_s.y()[0], s->y()[0], 0.0);
  LONGS_EQUAL(g_s.iterations(), s->iterations());
  s->~Solver();
}

// A NaN or infinite Hessian entry anywhere (diagonal, one side of an off-diagonal pair, both
// sides with opposite signs), in a definite and in a semidefinite (proximal) problem, is
// invalid input, never a NaN output. (P's finiteness is checked only when the factorization
// fails, since a successful one proves it: this test covers every way such an entry can reach
// the Cholesky.)
TEST(QpDegenerate, NonFiniteHessianEntries) {
  const double bad[3] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity()};
  int cases = 0;
  for (int semidef = 0; semidef < 2; ++semidef) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        for (int b = 0; b < 3; ++b) {
          for (int both = 0; both < 2; ++both) {
            if (both && i == j) continue;
            g_p.resize(3, 1);
            for (int r = 0; r < 3; ++r)
              for (int c = 0; c < 3; ++c) g_p.P(r, c) = r == c ? 2.0 : 0.5;
            if (semidef) {  // third variable without curvature: the proximal path
              for (int c = 0; c < 3; ++c) g_p.P(2, c) = g_p.P(c, 2) = 0.0;
            }
            for (int c = 0; c < 3; ++c) {
              g_p.q(c) = 1.0 - c;
              g_p.A(0, c) = 1.0;
            }
            g_p.l(0) = -1.0;
            g_p.u(0) = 1.0;
            expect(Status::kOptimal, solve_cold());
            g_p.P(i, j) = bad[b];
            if (both) g_p.P(j, i) = -bad[b];
            expect(Status::kInvalidInput, solve_cold());
            for (int c = 0; c < 3; ++c) CHECK_TRUE(std::isfinite(g_s.x()[c]));
            CHECK_TRUE(std::isfinite(g_s.y()[0]));
            ++cases;
          }
        }
      }
    }
  }
  CHECK_EQUAL(2 * (9 * 3 + 6 * 3), cases);
}
