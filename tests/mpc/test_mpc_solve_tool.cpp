// host_sim/tools/mpc_solve, run as a program on the files of tests/mpc/data: hand-worked
// optima (scalar LTI with and without an input bound, a scalar LTV problem), the quadrotor
// benchmark's step 0 against its exact first input, infeasible hard bounds as a status, and
// exit code 2 with one stderr line on malformed files.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "quadrotor_data.h"

#include <CppUTest/TestHarness.h>

namespace {

struct Run {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Run run_tool(const std::string& file, const std::string& extra = "") {
  const std::string base = std::string(HQPCTL_TOOL_TMP) + "/mpc_solve_test." + std::to_string(::getpid());
  const std::string cmd = std::string(HQPCTL_MPC_SOLVE) + " " + HQPCTL_MPC_TOOL_DATA + "/" + file + " " + extra + " >" +
                          base + ".out 2>" + base + ".err";
  const int rc = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

nlohmann::json result(const std::string& file, const std::string& extra = "") {
  const Run r = run_tool(file, extra);
  LONGS_EQUAL(0, r.code);
  const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  CHECK_FALSE(j.is_discarded());
  return j;
}

double at(const nlohmann::json& j, const char* key, int k, int i) {
  return j.at(key)[static_cast<size_t>(k)][static_cast<size_t>(i)].get<double>();
}

}  // namespace

TEST_GROUP(MpcSolveTool){};

// x+ = x + u, N = 1, J = u^2/2 + x1^2/2 from x0 = 2: u = -1, x1 = 1, J = 1.
TEST(MpcSolveTool, ScalarByHand) {
  const nlohmann::json j = result("scalar_n1.json");
  STRCMP_EQUAL("optimal", j.at("status").get<std::string>().c_str());
  DOUBLES_EQUAL(-1.0, at(j, "u", 0, 0), 1e-12);
  DOUBLES_EQUAL(1.0, at(j, "x", 1, 0), 1e-12);
  DOUBLES_EQUAL(1.0, j.at("objective").get<double>(), 1e-12);
}

// The same with u >= -0.5: u = -0.5, x1 = 1.5, J = 0.125 + 1.125 = 1.25.
TEST(MpcSolveTool, ScalarWithInputBoundByHand) {
  const nlohmann::json j = result("scalar_n1_bounded.json");
  STRCMP_EQUAL("optimal", j.at("status").get<std::string>().c_str());
  DOUBLES_EQUAL(-0.5, at(j, "u", 0, 0), 1e-12);
  DOUBLES_EQUAL(1.25, j.at("objective").get<double>(), 1e-12);
}

// LTV: x1 = x0 + u0, x2 = 2 x1 + u1, J = (u0^2 + u1^2 + x1^2 + x2^2)/2 from x0 = 1. Stationarity
// in u1 gives u1 = -x2, so x2 = x1; J = u0^2/2 + 3 x1^2/2, so u0 = -3/4, x1 = x2 = 1/4, u1 = -1/4,
// J = 3/8.
TEST(MpcSolveTool, TimeVaryingByHand) {
  const nlohmann::json j = result("scalar_ltv_n2.json");
  CHECK_TRUE(j.at("time_varying").get<bool>());
  DOUBLES_EQUAL(-0.75, at(j, "u", 0, 0), 1e-12);
  DOUBLES_EQUAL(-0.25, at(j, "u", 1, 0), 1e-12);
  DOUBLES_EQUAL(0.25, at(j, "x", 2, 0), 1e-12);
  DOUBLES_EQUAL(0.375, j.at("objective").get<double>(), 1e-12);
}

TEST(MpcSolveTool, QuadrotorStepZeroMatchesTheExactInput) {
  const hqpctl::test::QuadrotorBenchmark b = hqpctl::test::load_quadrotor(HQPCTL_MPC_DATA, 10);
  CHECK_TRUE(b.ok);
  for (const char* form : {"", "--repeat 3"}) {
    const nlohmann::json j = result("quadrotor_nh10_step0.json", form);
    STRCMP_EQUAL("optimal", j.at("status").get<std::string>().c_str());
    for (int i = 0; i < 4; ++i) DOUBLES_EQUAL(b.u0_exact[0][static_cast<size_t>(i)], at(j, "u", 0, i), 1e-9);
    LONGS_EQUAL(36, j.at("variables").get<int>());
  }
}

TEST(MpcSolveTool, InfeasibleHardBoundsAreAStatus) {
  const nlohmann::json j = result("infeasible_hard.json");
  STRCMP_EQUAL("infeasible", j.at("status").get<std::string>().c_str());
  for (const auto& row : j.at("u")) CHECK_TRUE(std::isfinite(row[0].get<double>()));
}

TEST(MpcSolveTool, MalformedInputExitsTwo) {
  for (const char* f :
       {"malformed_size.json", "malformed_missing.json", "malformed_syntax.json", "no_such_file.json"}) {
    const Run r = run_tool(f);
    LONGS_EQUAL(2, r.code);
    CHECK_TRUE(r.out.empty());
    LONGS_EQUAL(1, static_cast<long>(std::count(r.err.begin(), r.err.end(), '\n')));
  }
  const Run r = run_tool("scalar_n1.json", "--repeat zero");
  LONGS_EQUAL(2, r.code);
}
