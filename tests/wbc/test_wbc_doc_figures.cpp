// The memory figures core/wbc/README.md quotes, checked against sizeof (host x86-64 build), so
// the note fails this test instead of drifting when the stack's capacities change.
#include <cmath>

#include "core/model/robots/quadruped.h"
#include "core/wbc/model_adapter.h"
#include "core/wbc/wbc_controller.h"
#include "doc_figure.h"

#include <CppUTest/TestHarness.h>

using hqpctl::test::doc_figure;
namespace wbc = hqpctl::wbc;

TEST_GROUP(WbcDocFigures){};

// The README's sizes are in KiB rounded to the nearest one.
static double kib(double bytes) { return std::round(bytes / 1024.0); }

TEST(WbcDocFigures, ControllerSizesInReadmeMatchSizeof) {
  const char* readme = "core/wbc/README.md";
  const double d = doc_figure(readme, "`sizeof(WbcController<double>)` =");
  const double f = doc_figure(readme, "`sizeof(WbcController<float>)` =");
  const double a = doc_figure(readme, "`sizeof(ModelAdapter<double, Quadruped>)` =");
  CHECK(d > 0.0);
  CHECK(f > 0.0);
  CHECK(a > 0.0);
  DOUBLES_EQUAL(kib(sizeof(wbc::WbcController<double>)), d, 0.0);
  DOUBLES_EQUAL(kib(sizeof(wbc::WbcController<float>)), f, 0.0);
  DOUBLES_EQUAL(kib(sizeof(wbc::ModelAdapter<double, hqpctl::model::robots::Quadruped>)), a, 0.0);
}
