// The memory figures core/hqp/README.md quotes, checked against sizeof (host x86-64 build), so
// the note fails this test instead of drifting when a capacity or a buffer changes.
#include <cmath>

#include "core/hqp/hqp_solver.h"
#include "doc_figure.h"

#include <CppUTest/TestHarness.h>

using hqpctl::test::doc_figure;

TEST_GROUP(HqpDocFigures){};

// The README's sizes are in KiB rounded to the nearest one.
static double kib(double bytes) { return std::round(bytes / 1024.0); }

TEST(HqpDocFigures, SolverSizesInReadmeMatchSizeof) {
  using Solver = hqpctl::hqp::HqpSolver<double, 30, 4, 48, 44>;
  const double solver = doc_figure("core/hqp/README.md", "`sizeof(HqpSolver<double, 30, 4, 48, 44>)` =");
  const double qp = doc_figure("core/hqp/README.md", "`sizeof(HqpSolver<double, 30, 4, 48, 44>::QpSolverType)` =");
  CHECK(solver > 0.0);
  CHECK(qp > 0.0);
  DOUBLES_EQUAL(kib(sizeof(Solver)), solver, 0.0);
  DOUBLES_EQUAL(kib(sizeof(Solver::QpSolverType)), qp, 0.0);
}
