// hqp_solve: solve one QP given as JSON and print the result as JSON.
//
//   hqp_solve FILE.json                 {status, objective, x, y, iterations, solve_time_us, ...}
//   hqp_solve FILE.json --repeat N      + solve_time_us_median, solve_time_us_max (cold each time)
//   hqp_solve --sequence FILE.jsonl     one problem per line, same sizes, warm-started, one
//                                       result line per problem
//
// Problem form (the Maros-Meszaros files of tests/data): minimize 1/2 x'Px + q'x + r subject to
// l <= Ax <= u; P, q, r optional, A, l, u optional (no rows); n and m implied by the arrays;
// |bound| >= 1e20 is infinite. Malformed input: one line on stderr, exit code 2.
// A document with a top-level "levels" key is a hierarchical problem (see hqp_file.h).
#include <time.h>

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

namespace hqpctl::tools {

double thread_cpu_time_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// Default when no HQP support is linked in: the real one (strong symbol) replaces it.
__attribute__((weak)) int run_hqp_file(const nlohmann::json& /*doc*/, const ToolOptions& opts) {
  std::fprintf(stderr, "hqp_solve: %s: hierarchical problems (\"levels\") are not supported by this build\n",
               opts.path.c_str());
  return 2;
}

}  // namespace hqpctl::tools

namespace {

using hqpctl::tools::ToolOptions;
constexpr int kMaxN = 300;   // host capacity: variables
constexpr int kMaxM = 1100;  // host capacity: rows
using HostProblem = hqpctl::qp::Problem<double, kMaxN, kMaxM>;
using HostSolver = hqpctl::qp::Solver<double, kMaxN, kMaxM>;

// Large: static storage, never the stack.
HostProblem g_problem;
HostSolver g_solver;

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double number(const nlohmann::json& v, const char* what) {
  if (!v.is_number()) throw InputError(std::string(what) + ": expected a number");
  const double d = v.get<double>();
  if (std::isnan(d)) throw InputError(std::string(what) + ": NaN");
  return d;
}

std::vector<double> vec(const nlohmann::json& doc, const char* key) {
  const nlohmann::json& v = doc.at(key);
  if (!v.is_array()) throw InputError(std::string(key) + ": expected an array of numbers");
  std::vector<double> out;
  out.reserve(v.size());
  for (const auto& e : v) out.push_back(number(e, key));
  return out;
}

std::vector<std::vector<double>> mat(const nlohmann::json& doc, const char* key) {
  const nlohmann::json& v = doc.at(key);
  if (!v.is_array()) throw InputError(std::string(key) + ": expected an array of rows");
  std::vector<std::vector<double>> out;
  out.reserve(v.size());
  for (const auto& row : v) {
    if (!row.is_array()) throw InputError(std::string(key) + ": expected an array of rows");
    std::vector<double> r;
    r.reserve(row.size());
    for (const auto& e : row) r.push_back(number(e, key));
    out.push_back(std::move(r));
  }
  return out;
}

struct Loaded {
  int n = 0;
  int m = 0;
  double r = 0.0;
  std::vector<double> P;  // n*n row-major
  std::vector<double> A;  // m*n row-major
};

// Parses one problem object into g_problem. Throws InputError on anything malformed.
Loaded load(const nlohmann::json& doc) {
  if (!doc.is_object()) throw InputError("expected a JSON object");
  Loaded L;
  std::vector<double> q;
  std::vector<std::vector<double>> P;
  std::vector<std::vector<double>> A;
  std::vector<double> l;
  std::vector<double> u;
  const bool has_q = doc.contains("q");
  const bool has_P = doc.contains("P");
  const bool has_A = doc.contains("A");
  if (has_q) q = vec(doc, "q");
  if (has_P) P = mat(doc, "P");
  if (has_A) A = mat(doc, "A");
  if (doc.contains("l")) l = vec(doc, "l");
  if (doc.contains("u")) u = vec(doc, "u");
  if (doc.contains("r")) L.r = number(doc.at("r"), "r");
  int n = -1;
  if (has_q) n = static_cast<int>(q.size());
  else if (has_P) n = static_cast<int>(P.size());
  else if (has_A && !A.empty()) n = static_cast<int>(A[0].size());
  if (n <= 0) throw InputError("cannot determine a positive number of variables (q, P or A)");
  const int m = has_A ? static_cast<int>(A.size()) : 0;
  if (!has_q) q.assign(static_cast<size_t>(n), 0.0);
  if (has_P && static_cast<int>(P.size()) != n) throw InputError("P: expected " + std::to_string(n) + " rows");
  for (const auto& row : P) {
    if (static_cast<int>(row.size()) != n) throw InputError("P: expected " + std::to_string(n) + " columns");
  }
  for (const auto& row : A) {
    if (static_cast<int>(row.size()) != n) throw InputError("A: expected " + std::to_string(n) + " columns");
  }
  if (!doc.contains("l")) l.assign(static_cast<size_t>(m), -hqpctl::qp::kInfinity);
  if (!doc.contains("u")) u.assign(static_cast<size_t>(m), hqpctl::qp::kInfinity);
  if (static_cast<int>(l.size()) != m) throw InputError("l: expected " + std::to_string(m) + " entries");
  if (static_cast<int>(u.size()) != m) throw InputError("u: expected " + std::to_string(m) + " entries");
  if (n > kMaxN || m > kMaxM) {
    throw InputError("problem too large: n=" + std::to_string(n) + ", m=" + std::to_string(m) +
                     " (capacity " + std::to_string(kMaxN) + " x " + std::to_string(kMaxM) + ")");
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(q[static_cast<size_t>(i)])) throw InputError("q: non-finite value");
  }
  g_problem.resize(n, m);
  L.n = n;
  L.m = m;
  L.P.assign(static_cast<size_t>(n) * static_cast<size_t>(n), 0.0);
  L.A.assign(static_cast<size_t>(m) * static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    g_problem.q(i) = q[static_cast<size_t>(i)];
    for (int j = 0; has_P && j < n; ++j) {
      const double v = P[static_cast<size_t>(i)][static_cast<size_t>(j)];
      g_problem.P(i, j) = v;
      L.P[static_cast<size_t>(i * n + j)] = v;
    }
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      const double v = A[static_cast<size_t>(i)][static_cast<size_t>(j)];
      g_problem.A(i, j) = v;
      L.A[static_cast<size_t>(i * n + j)] = v;
    }
    // Large finite values stand for infinity; clamp so the solver sees its convention.
    g_problem.l(i) = std::max(l[static_cast<size_t>(i)], -hqpctl::qp::kInfinity);
    g_problem.u(i) = std::min(u[static_cast<size_t>(i)], hqpctl::qp::kInfinity);
  }
  return L;
}

nlohmann::json result_json(const Loaded& L, double time_us) {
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
  const Loaded L = load(doc);
  const int reps = opts.repeat > 0 ? opts.repeat : 1;
  std::vector<double> times;
  times.reserve(static_cast<size_t>(reps));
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
      const Loaded L = load(doc);
      if (n0 >= 0 && (L.n != n0 || L.m != m0)) {
        throw InputError("sizes differ from the first line (n=" + std::to_string(n0) +
                         ", m=" + std::to_string(m0) + ")");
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
  std::fprintf(stderr, "usage: hqp_solve FILE.json [--repeat N] [--mode hierarchical|weighted|nullspace] | "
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
