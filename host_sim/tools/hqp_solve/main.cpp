// hqp_solve: solve one QP given as JSON and print the result as JSON.
//
//   hqp_solve FILE.json                 {status, objective, x, y, iterations, solve_time_us, ...}
//   hqp_solve FILE.json --repeat N      + solve_time_us_median, solve_time_us_max (cold each time,
//                                       after one untimed warm-up solve)
//   hqp_solve --sequence FILE.jsonl     one problem per line, same sizes, warm-started, one
//                                       result line per problem
//
// Problem form (the Maros-Meszaros files of tests/data): minimize 1/2 x'Px + q'x + r subject to
// l <= Ax <= u; P, q, r optional, A, l, u optional (no rows); n and m implied by the arrays;
// |bound| >= 1e20 is infinite. Malformed input: one line on stderr, exit code 2.
// A document with a top-level "levels" key is a hierarchical problem (see hqp_file.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/qp/qp_solver.h"
#include "hqp_file.h"
#include "qp_file.h"

namespace hqpctl::tools {

// Default when no HQP support is linked in: the real one (strong symbol) replaces it.
__attribute__((weak)) int run_hqp_file(const nlohmann::json& /*doc*/, const ToolOptions& opts) {
  std::fprintf(stderr, "hqp_solve: %s: hierarchical problems (\"levels\") are not supported by this build\n",
               opts.path.c_str());
  return 2;
}

}  // namespace hqpctl::tools

namespace {

using hqpctl::tools::InputError;
using hqpctl::tools::QpLoaded;
using hqpctl::tools::ToolOptions;
using HostSolver = hqpctl::qp::Solver<double, hqpctl::tools::kQpMaxN, hqpctl::tools::kQpMaxM>;

// Large: static storage, never the stack.
hqpctl::tools::HostQpProblem g_problem;
HostSolver g_solver;

nlohmann::json result_json(const QpLoaded& L, double time_us) {
  const auto r = g_solver.result();
  nlohmann::json out;
  out["status"] = hqpctl::qp::to_string(r.status);
  out["objective"] = r.objective + L.r;
  std::vector<double> x(r.x, r.x + L.n);
  std::vector<double> y(r.y, r.y + L.m);
  out["x"] = x;
  out["y"] = y;
  out["iterations"] = r.iterations;
  out["prox_iterations"] = r.prox_iterations;
  out["solve_time_us"] = time_us;
  out["kkt"] = {{"stationarity", r.kkt.stationarity},
                {"primal", r.kkt.primal},
                {"dual", r.kkt.dual},
                {"complementarity", r.kkt.complementarity}};
  return out;
}

nlohmann::json parse_json(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("malformed JSON: ") + e.what());
  }
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot open file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

int run_single(const ToolOptions& opts) {
  const nlohmann::json doc = parse_json(read_file(opts.path));
  if (doc.is_object() && doc.contains("levels")) return hqpctl::tools::run_hqp_file(doc, opts);
  const QpLoaded L = hqpctl::tools::load_qp(doc, g_problem);
  const int reps = opts.repeat > 0 ? opts.repeat : 1;
  std::vector<double> times;
  times.reserve(static_cast<size_t>(reps));
  // Untimed first solve (as the HQP path): the first touch of the large static workspace costs
  // page faults (hundreds of microseconds), which is not the algorithm's time.
  g_solver.reset();
  g_solver.solve(g_problem);
  for (int k = 0; k < reps; ++k) {
    g_solver.reset();  // cold each time
    const double t0 = hqpctl::tools::thread_cpu_time_us();
    g_solver.solve(g_problem);
    times.push_back(hqpctl::tools::thread_cpu_time_us() - t0);
  }
  nlohmann::json out = result_json(L, times.front());
  if (opts.repeat > 0) {
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    const size_t mid = sorted.size() / 2;
    const double median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
    out["solve_time_us"] = median;
    out["solve_time_us_median"] = median;
    out["solve_time_us_max"] = sorted.back();
    out["repeat"] = reps;
  }
  std::printf("%s\n", out.dump().c_str());
  return 0;
}

int run_sequence(const ToolOptions& opts) {
  std::ifstream f(opts.path);
  if (!f) throw InputError("cannot open file");
  std::string line;
  int lineno = 0;
  int n0 = -1;
  int m0 = -1;
  std::vector<double> prevP;
  std::vector<double> prevA;
  bool have_prev = false;
  g_solver.reset();
  while (std::getline(f, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines
    try {
      const nlohmann::json doc = parse_json(line);
      if (doc.is_object() && doc.contains("levels")) {
        ToolOptions o = opts;
        o.sequence = true;
        const int rc = hqpctl::tools::run_hqp_file(doc, o);
        if (rc != 0) return rc;
        continue;
      }
      const QpLoaded L = hqpctl::tools::load_qp(doc, g_problem);
      if (n0 >= 0 && (L.n != n0 || L.m != m0)) {
        throw InputError("sizes differ from the first line (n=" + std::to_string(n0) + ", m=" + std::to_string(m0) +
                         ")");
      }
      n0 = L.n;
      m0 = L.m;
      // Only the caller knows whether P and A changed; the tool checks by comparing.
      const bool same = have_prev && L.P == prevP && L.A == prevA;
      const double t0 = hqpctl::tools::thread_cpu_time_us();
      g_solver.solve(g_problem, same ? hqpctl::qp::Matrices::kUnchanged : hqpctl::qp::Matrices::kChanged);
      const double dt = hqpctl::tools::thread_cpu_time_us() - t0;
      nlohmann::json out = result_json(L, dt);
      out["line"] = lineno;
      out["matrices_unchanged"] = same;
      std::printf("%s\n", out.dump().c_str());
      prevP = L.P;
      prevA = L.A;
      have_prev = true;
    } catch (const InputError& e) {
      throw InputError("line " + std::to_string(lineno) + ": " + e.what());
    } catch (const nlohmann::json::exception& e) {
      throw InputError("line " + std::to_string(lineno) + ": " + e.what());
    }
  }
  return 0;
}

void usage() {
  std::fprintf(stderr,
               "usage: hqp_solve FILE.json [--repeat N] [--mode hierarchical|weighted|nullspace] | "
               "hqp_solve --sequence FILE.jsonl\n");
}

}  // namespace

int main(int argc, char** argv) {
  ToolOptions opts;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--repeat") {
        if (i + 1 >= argc) throw InputError("--repeat needs a count");
        const std::string v = argv[++i];
        size_t pos = 0;
        long r = 0;
        try {
          r = std::stol(v, &pos);
        } catch (const std::exception&) {
          pos = 0;
        }
        if (pos != v.size() || r < 1 || r > 100000000) throw InputError("--repeat: expected a positive integer");
        opts.repeat = static_cast<int>(r);
      } else if (a == "--sequence") {
        if (i + 1 >= argc) throw InputError("--sequence needs a file");
        opts.sequence = true;
        opts.path = argv[++i];
      } else if (a == "--mode") {
        if (i + 1 >= argc) throw InputError("--mode needs hierarchical, weighted or nullspace");
        opts.mode = argv[++i];
        if (opts.mode != "hierarchical" && opts.mode != "weighted" && opts.mode != "nullspace")
          throw InputError("--mode: expected hierarchical, weighted or nullspace");
      } else if (a == "-h" || a == "--help") {
        usage();
        return 0;
      } else if (!a.empty() && a[0] == '-') {
        throw InputError("unknown option " + a);
      } else {
        if (!opts.path.empty()) throw InputError("more than one input file");
        opts.path = a;
      }
    }
    if (opts.path.empty()) {
      usage();
      return 2;
    }
    std::fflush(stdout);
    return opts.sequence ? run_sequence(opts) : run_single(opts);
  } catch (const InputError& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "hqp_solve: %s: %s\n", opts.path.empty() ? "-" : opts.path.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "hqp_solve: %s: %s\n", opts.path.empty() ? "-" : opts.path.c_str(), e.what());
    return 2;
  }
}
