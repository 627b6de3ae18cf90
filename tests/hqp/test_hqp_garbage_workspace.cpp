// The HQP of a controller lives in heap memory that nobody zeroes: its solve must not depend on
// what the workspace held before. Stack: tests/wbc/data/hqp_three_legs_cold.json (hqp_solve
// format; C x <= d, dl <= C x), on which the level-2 feasibility QP once met a row with a tiny
// (rounding-level) but independent projection, took the huge full step for a partial one and
// dropped working-set member -1: an out-of-bounds read of ws_row[-1], then writes through it
// (valgrind "uninitialised value" in drop_from_working_set, segfaults). One solver placed in
// zeroed storage and one in storage filled with 0xA5 must give the same, bit-identical result.
#include <cstdio>
#include <fstream>
#include <new>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/hqp/hqp_solver.h"
#include "core/hqp/stack.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;

namespace {

// The controller's capacities (core/wbc/wbc_dims.h): 30 variables, 6 levels, 66 / 32 rows.
using Stack = hqp::Stack<double, 30, 6, 66, 32>;
using Hqp = hqp::HqpSolver<double, 30, 6, 66, 32>;

struct alignas(Hqp) HqpStorage {
  unsigned char bytes[sizeof(Hqp)];
};

Stack g_stack;
HqpStorage g_zeroed;   // static: zero-initialised
HqpStorage g_garbage;  // filled with 0xA5 before use

double bound(const nlohmann::json& lev, const char* key, size_t i, double dflt) {
  if (!lev.contains(key)) return dflt;
  const double v = lev[key][i].get<double>();
  return v > hqp::kInfinity ? hqp::kInfinity : (v < -hqp::kInfinity ? -hqp::kInfinity : v);
}

bool load(const char* path) {
  std::ifstream f(path);
  if (!f.good()) return false;
  std::stringstream ss;
  ss << f.rdbuf();
  const nlohmann::json doc = nlohmann::json::parse(ss.str(), nullptr, false);
  if (doc.is_discarded()) return false;
  const int nx = doc["nx"].get<int>();
  if (!g_stack.reset(nx)) return false;
  for (const auto& lev : doc["levels"]) {
    if (g_stack.add_level() < 0) return false;
    const size_t me = lev.contains("A") ? lev["A"].size() : 0;
    const size_t mi = lev.contains("C") ? lev["C"].size() : 0;
    for (size_t i = 0; i < me; ++i) {
      double* a = g_stack.add_equality(lev.contains("b") ? lev["b"][i].get<double>() : 0.0);
      if (a == nullptr) return false;
      for (int j = 0; j < nx; ++j) a[j] = lev["A"][i][static_cast<size_t>(j)].get<double>();
    }
    for (size_t i = 0; i < mi; ++i) {
      double* c = g_stack.add_inequality(bound(lev, "dl", i, -hqp::kInfinity), bound(lev, "d", i, 0.0));
      if (c == nullptr) return false;
      for (int j = 0; j < nx; ++j) c[j] = lev["C"][i][static_cast<size_t>(j)].get<double>();
    }
  }
  return true;
}

}  // namespace

TEST_GROUP(HqpGarbageWorkspace){};

TEST(HqpGarbageWorkspace, ThreeLegsColdSameResultAsZeroedWorkspace) {
  CHECK_TRUE(load(HQP_WBC_DATA "/hqp_three_legs_cold.json"));
  for (unsigned char& b : g_garbage.bytes) b = 0xA5;
#pragma push_macro("new")
#undef new  // CppUTest's leak detector redefines new; placement new needs the plain one
  Hqp* zeroed = new (g_zeroed.bytes) Hqp();
  Hqp* garbage = new (g_garbage.bytes) Hqp();
#pragma pop_macro("new")
  const hqp::Status s0 = zeroed->solve(g_stack);
  const hqp::Status s1 = garbage->solve(g_stack);
  std::printf("\n[hqp garbage workspace] status %s / %s, iterations %d / %d\n", hqp::to_string(s0), hqp::to_string(s1),
              zeroed->total_iterations(), garbage->total_iterations());
  STRCMP_EQUAL(hqp::to_string(hqp::Status::kOptimal), hqp::to_string(s0));
  STRCMP_EQUAL(hqp::to_string(s0), hqp::to_string(s1));
  for (int j = 0; j < g_stack.nx(); ++j) DOUBLES_EQUAL(zeroed->x()[j], garbage->x()[j], 0.0);
  LONGS_EQUAL(zeroed->num_levels(), garbage->num_levels());
  for (int p = 0; p < zeroed->num_levels(); ++p) {
    STRCMP_EQUAL(hqp::to_string(zeroed->level(p).status), hqp::to_string(garbage->level(p).status));
    STRCMP_EQUAL(hqp::to_string(zeroed->level(p).path), hqp::to_string(garbage->level(p).path));
    LONGS_EQUAL(zeroed->level(p).iterations, garbage->level(p).iterations);
    // a level QP needs far fewer iterations than its cap (4 (n + m) + 50) on this stack
    CHECK(zeroed->level(p).iterations < 50);
  }
  zeroed->~Hqp();
  garbage->~Hqp();
}
