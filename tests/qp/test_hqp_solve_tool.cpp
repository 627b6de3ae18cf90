// host_sim/tools/hqp_solve, run as a program: results on good input (checked against the
// published Maros-Meszaros objective and hand-computed values), exit code 2 with one line on
// stderr for malformed input, and the --repeat / --sequence modes.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

// CppUTest last: its leak-detector macros must not see library headers.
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

Run run_tool(const std::string& args) {
  // Per-process names: ctest runs each TEST as its own process, often two at a time.
  const std::string base = std::string(HQPCTL_TOOL_TMP) + "/hqp_solve_test." + std::to_string(::getpid());
  const std::string cmd = std::string(HQPCTL_HQP_SOLVE) + " " + args + " >" + base + ".out 2>" + base + ".err";
  const int rc = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

std::string write_tmp(const char* name, const std::string& text) {
  const std::string path = std::string(HQPCTL_TOOL_TMP) + "/" + std::to_string(::getpid()) + "." + name;
  std::ofstream f(path);
  f << text;
  return path;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// stdout_lines: results printed before the error (a --sequence prints its good lines).
void expect_error(const std::string& args, int stdout_lines = 0) {
  const Run r = run_tool(args);
  LONGS_EQUAL(2, r.code);
  LONGS_EQUAL(1, lines(r.err));
  LONGS_EQUAL(stdout_lines, lines(r.out));
}

}  // namespace

TEST_GROUP(HqpSolveTool){};

TEST(HqpSolveTool, SolvesAMarosMeszarosFile) {
  const Run r = run_tool(std::string(HQPCTL_MM_DIR) + "/HS21.json");
  LONGS_EQUAL(0, r.code);
  const auto j = nlohmann::json::parse(r.out, nullptr, false);
  CHECK_FALSE(j.is_discarded());
  STRCMP_EQUAL("optimal", j["status"].get<std::string>().c_str());
  DOUBLES_EQUAL(-99.96, j["objective"].get<double>(), 1e-6);  // published, includes r
  LONGS_EQUAL(2, static_cast<long>(j["x"].size()));
  LONGS_EQUAL(3, static_cast<long>(j["y"].size()));
  CHECK_TRUE(j.contains("iterations"));
  CHECK_TRUE(j["solve_time_us"].get<double>() >= 0.0);
}

TEST(HqpSolveTool, RepeatReportsMedianAndMax) {
  const Run r = run_tool(std::string(HQPCTL_MM_DIR) + "/HS35.json --repeat 5");
  LONGS_EQUAL(0, r.code);
  const auto j = nlohmann::json::parse(r.out, nullptr, false);
  CHECK_TRUE(j["solve_time_us_max"].get<double>() >= j["solve_time_us_median"].get<double>());
  DOUBLES_EQUAL(0.11111111, j["objective"].get<double>(), 1e-7);
}

// min 1/2 x^2 - c x s.t. x <= 1: x = min(c, 1); objective -c^2/2 or 1/2 - c.
TEST(HqpSolveTool, SequenceOneLinePerProblem) {
  std::string text;
  const double cs[3] = {0.5, 2.0, 3.0};
  for (double c : cs) {
    text += "{\"P\": [[1]], \"q\": [" + std::to_string(-c) + "], \"A\": [[1]], \"l\": [-1e20], \"u\": [1]}\n";
  }
  const std::string path = write_tmp("seq.jsonl", text);
  const Run r = run_tool("--sequence " + path);
  LONGS_EQUAL(0, r.code);
  LONGS_EQUAL(3, lines(r.out));
  std::istringstream is(r.out);
  std::string line;
  int k = 0;
  while (std::getline(is, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    const double c = cs[k++];
    const double x = c < 1.0 ? c : 1.0;
    DOUBLES_EQUAL(x, j["x"][0].get<double>(), 1e-12);
    DOUBLES_EQUAL(0.5 * x * x - c * x, j["objective"].get<double>(), 1e-12);
  }
}

TEST(HqpSolveTool, MalformedInputExitsWithTwo) {
  expect_error(write_tmp("bad1.json", "{\"P\": [[1]], \"q\": [1"));                               // truncated
  expect_error(write_tmp("bad2.json", "{\"P\": [[1, 2]], \"q\": [1]}"));                          // P not n x n
  expect_error(write_tmp("bad3.json", "{\"q\": [1, \"a\"]}"));                                    // non-number
  expect_error(write_tmp("bad4.json", "{\"q\": [1], \"A\": [[1]], \"l\": [0, 1], \"u\": [1]}"));  // l size
  expect_error(write_tmp("bad5.json", "[1, 2, 3]"));                                              // not an object
  expect_error(write_tmp("bad6.json", "{\"q\": [1], \"A\": [[1, 1]], \"l\": [0], \"u\": [1]}"));  // A width
  expect_error(write_tmp("bad7.json", "{\"q\": [null]}"));                                        // null
  expect_error(std::string(HQPCTL_TOOL_TMP) + "/does_not_exist.json");
  expect_error(std::string(HQPCTL_MM_DIR) + "/HS21.json --repeat x");
  // Over capacity (301 variables).
  std::string big = "{\"q\": [";
  for (int i = 0; i < 301; ++i) big += i ? ",0" : "0";
  big += "]}";
  expect_error(write_tmp("bad8.json", big));
  // A sequence whose second line changes size.
  expect_error(
      "--sequence " + write_tmp("bad9.jsonl", "{\"P\": [[1]], \"q\": [1]}\n{\"P\": [[1,0],[0,1]], \"q\": [1,1]}\n"), 1);
}

TEST(HqpSolveTool, InfeasibleIsAStatusNotAnError) {
  const Run r = run_tool(
      write_tmp("inf.json", "{\"P\": [[1]], \"q\": [0], \"A\": [[1],[1]], \"l\": [1, -1e20], \"u\": [1e20, 0]}"));
  LONGS_EQUAL(0, r.code);
  const auto j = nlohmann::json::parse(r.out, nullptr, false);
  STRCMP_EQUAL("infeasible", j["status"].get<std::string>().c_str());
}
