// hqp_solve's loaders (qp_file.h, hqp_file.h): what they accept is what the solvers' input
// contracts accept; the rest is malformed input (exception -> the tool's exit code 2). The
// rejected documents are the ones tests/fuzz found accepted (corpus/qp_json/regression_*,
// corpus/hqp_json/regression_*): the solver then reported invalid_input with exit code 0.
// The JSON library and the loaders' headers before CppUTest (its leak macros redefine new).
#include <nlohmann/json.hpp>

#include "hqp_file.h"
#include "qp_file.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using nlohmann::json;

namespace {
tools::HostQpProblem g_qp;
tools::HostHqpStack g_stack;

bool qp_rejected(const char* text) {
  try {
    tools::load_qp(json::parse(text), g_qp);
  } catch (const tools::InputError&) {
    return true;
  }
  return false;
}

bool hqp_rejected(const char* text) {
  try {
    tools::load_hqp(json::parse(text), g_stack);
  } catch (const tools::HqpInputError&) {
    return true;
  }
  return false;
}
}  // namespace

TEST_GROUP(HqpSolveFiles){};

TEST(HqpSolveFiles, QpLoaderKeepsValuesAndClampsInfiniteBounds) {
  const tools::QpLoaded L = tools::load_qp(
      json::parse(R"({"P": [[2, 0.5], [0.5, 1]], "q": [1, -1], "A": [[1, 2]], "l": [-1e30], "u": [3]})"), g_qp);
  LONGS_EQUAL(2, L.n);
  LONGS_EQUAL(1, L.m);
  DOUBLES_EQUAL(0.5, g_qp.P(0, 1), 0.0);
  DOUBLES_EQUAL(-1.0, g_qp.q(1), 0.0);
  DOUBLES_EQUAL(2.0, g_qp.A(0, 1), 0.0);
  DOUBLES_EQUAL(-1e20, g_qp.l(0), 0.0);
  DOUBLES_EQUAL(3.0, g_qp.u(0), 0.0);
}

TEST(HqpSolveFiles, QpLoaderRejectsEmptyRows) {
  CHECK_TRUE(qp_rejected(R"({"P": [[1.0]], "q": [-1], "A": [[1]], "l": [1.5], "u": [0.5]})"));
  CHECK_TRUE(qp_rejected(R"({"q": [0], "A": [[1]], "l": [1e20], "u": [1e20]})"));
  CHECK_TRUE(qp_rejected(R"({"q": [0], "A": [[1]], "l": [-1e25], "u": [-1e20]})"));
  CHECK_FALSE(qp_rejected(R"({"q": [0], "A": [[1]], "l": [2], "u": [2]})"));  // equality row
}

TEST(HqpSolveFiles, HqpLoaderRejectsWhatTheSolverCalls_invalid_input) {
  CHECK_TRUE(hqp_rejected(R"({"nx": 1, "levels": [{"A": [[1]], "weights": [-1]}]})"));
  CHECK_TRUE(hqp_rejected(R"({"nx": 1, "levels": [{"C": [[1]], "d": [0], "dl": [1]}]})"));
  CHECK_TRUE(hqp_rejected(R"({"nx": 1, "levels": [{"C": [[1]], "d": [-1e20]}]})"));
  CHECK_TRUE(hqp_rejected(R"({"nx": 1, "levels": [{"A": [[1]], "C": [[1]], "d": [1], "weights": [1, 0]}]})"));
  // an equality weight of 0 is allowed (the row drops out of the level's objective)
  CHECK_FALSE(hqp_rejected(R"({"nx": 1, "levels": [{"A": [[1]], "b": [2], "weights": [0]}]})"));
  LONGS_EQUAL(1, g_stack.num_levels());
  LONGS_EQUAL(1, g_stack.num_eq(0));
  DOUBLES_EQUAL(2.0, g_stack.eq_rhs(0, 0), 0.0);
}
