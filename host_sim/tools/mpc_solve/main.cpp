// mpc_solve: solve one linear MPC problem given as JSON and print the result as JSON.
//
//   mpc_solve FILE.json              {status, objective, u0, u, x, iterations, solve_time_us, ...}
//   mpc_solve FILE.json --repeat N   + solve_time_us_median / _max (the step repeated N times on a
//                                    fresh build: cold each time)
//
// The format (core/mpc/README.md, "mpc_solve"): A, B (or per-stage "ltv": {A, B, c}), C, Q, R, P
// (terminal), S (rate weight), N (horizon), M (control horizon), bounds, x0, u_prev, reference,
// options. Malformed input: one line on stderr, exit code 2. Capacities: nx, ny <= 16, nu <= 8,
// N <= 60, rate bounds on <= 8 inputs, state bounds on <= 16 components.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/mpc/linear_mpc.h"

namespace {

using nlohmann::json;
namespace mpc = hqpctl::mpc;
constexpr int kNx = 16, kNu = 8, kNy = 16, kHorizon = 60;
using LtiSize = mpc::MpcSize<kNx, kNu, kNy, kHorizon, kNx, kNu, false>;
using LtvSize = mpc::MpcSize<kNx, kNu, kNy, kHorizon, kNx, kNu, true>;

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double num(const json& v, const std::string& what) {
  if (v.is_null()) return 1e20;  // absent bound component
  if (!v.is_number()) throw InputError(what + ": expected a number");
  return v.get<double>();
}

std::vector<double> vec(const json& doc, const char* key, int n, bool required) {
  if (!doc.contains(key)) {
    if (required) throw InputError(std::string("missing \"") + key + "\"");
    return {};
  }
  const json& v = doc.at(key);
  if (!v.is_array() || static_cast<int>(v.size()) != n)
    throw InputError(std::string("\"") + key + "\": expected " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const json& e : v) out.push_back(num(e, key));
  return out;
}

std::vector<double> mat(const json& v, int r, int c, const std::string& what) {
  if (!v.is_array() || static_cast<int>(v.size()) != r)
    throw InputError(what + ": expected " + std::to_string(r) + " rows");
  std::vector<double> out;
  for (const json& row : v) {
    if (!row.is_array() || static_cast<int>(row.size()) != c)
      throw InputError(what + ": expected rows of " + std::to_string(c) + " numbers");
    for (const json& e : row) {
      if (!e.is_number()) throw InputError(what + ": expected numbers");
      out.push_back(e.get<double>());
    }
  }
  return out;
}

int get_int(const json& doc, const char* key, int def, int lo, int hi) {
  if (!doc.contains(key)) {
    if (def < lo) throw InputError(std::string("missing \"") + key + "\"");
    return def;
  }
  const json& v = doc.at(key);
  if (!v.is_number_integer()) throw InputError(std::string("\"") + key + "\": expected an integer");
  const int k = v.get<int>();
  if (k < lo || k > hi)
    throw InputError(std::string("\"") + key + "\": " + std::to_string(k) + " outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return k;
}

// Bounds given as "x_min" etc. in "bounds": a number (every component) or a list (null = none).
std::vector<double> bound(const json& b, const char* key, int n, double absent) {
  if (!b.contains(key) || b.at(key).is_null()) return std::vector<double>(static_cast<size_t>(n), absent);
  const json& v = b.at(key);
  if (v.is_number()) return std::vector<double>(static_cast<size_t>(n), v.get<double>());
  std::vector<double> out = vec(b, key, n, true);
  for (double& d : out)
    if (d == 1e20) d = absent;
  return out;
}

template <typename Setter>
void fill(Setter&& at, const std::vector<double>& v, int r, int c) {
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) at(i, j) = v[static_cast<size_t>(i * c + j)];
}

struct Dims {
  int nx, nu, ny, N, M;
  bool ltv;
};

// Dynamics and outputs: A, B (C, c) or the per-stage "ltv" lists.
template <typename Mpc>
void load_model(const json& doc, const Dims& d, Mpc& m) {
  if (d.ltv) {
    const json& l = doc.at("ltv");
    if (!l.is_object() || !l.contains("A") || !l.contains("B") || !l.at("A").is_array() || !l.at("B").is_array() ||
        static_cast<int>(l.at("A").size()) != d.N || static_cast<int>(l.at("B").size()) != d.N)
      throw InputError("\"ltv\": expected A and B lists of N matrices");
    for (int k = 0; k < d.N; ++k) {
      fill([&](int i, int j) -> double& { return m.A(k, i, j); },
           mat(l.at("A")[static_cast<size_t>(k)], d.nx, d.nx, "ltv.A"), d.nx, d.nx);
      fill([&](int i, int j) -> double& { return m.B(k, i, j); },
           mat(l.at("B")[static_cast<size_t>(k)], d.nx, d.nu, "ltv.B"), d.nx, d.nu);
      if (l.contains("c")) {
        if (!l.at("c").is_array() || static_cast<int>(l.at("c").size()) != d.N)
          throw InputError("\"ltv.c\": expected N vectors");
        const std::vector<double> c = vec(json{{"c", l.at("c")[static_cast<size_t>(k)]}}, "c", d.nx, true);
        for (int i = 0; i < d.nx; ++i) m.c(k, i) = c[static_cast<size_t>(i)];
      }
      if (doc.contains("C"))
        fill([&](int i, int j) -> double& { return m.C(k, i, j); }, mat(doc.at("C"), d.ny, d.nx, "C"), d.ny, d.nx);
    }
  } else {
    if (!doc.contains("A") || !doc.contains("B")) throw InputError("missing \"A\" or \"B\" (or \"ltv\")");
    fill([&](int i, int j) -> double& { return m.A(i, j); }, mat(doc.at("A"), d.nx, d.nx, "A"), d.nx, d.nx);
    fill([&](int i, int j) -> double& { return m.B(i, j); }, mat(doc.at("B"), d.nx, d.nu, "B"), d.nx, d.nu);
    if (doc.contains("c")) {
      const std::vector<double> c = vec(doc, "c", d.nx, true);
      for (int i = 0; i < d.nx; ++i) m.c(i) = c[static_cast<size_t>(i)];
    }
    if (doc.contains("C"))
      fill([&](int i, int j) -> double& { return m.C(i, j); }, mat(doc.at("C"), d.ny, d.nx, "C"), d.ny, d.nx);
  }
  if (!doc.contains("C") && d.ny != d.nx) throw InputError("\"C\" is required when ny != nx");
}

// Weights Q, R, P (or Pf), S and the bounds.
template <typename Mpc>
void load_weights_and_bounds(const json& doc, const Dims& d, Mpc& m) {
  if (!doc.contains("Q") || !doc.contains("R")) throw InputError("missing \"Q\" or \"R\"");
  fill([&](int i, int j) -> double& { return m.Q(i, j); }, mat(doc.at("Q"), d.ny, d.ny, "Q"), d.ny, d.ny);
  fill([&](int i, int j) -> double& { return m.R(i, j); }, mat(doc.at("R"), d.nu, d.nu, "R"), d.nu, d.nu);
  const char* pkey = doc.contains("P") ? "P" : "Pf";
  if (!doc.contains(pkey)) throw InputError("missing \"P\" (terminal weight)");
  fill([&](int i, int j) -> double& { return m.Pf(i, j); }, mat(doc.at(pkey), d.nx, d.nx, pkey), d.nx, d.nx);
  if (doc.contains("S"))
    fill([&](int i, int j) -> double& { return m.S(i, j); }, mat(doc.at("S"), d.nu, d.nu, "S"), d.nu, d.nu);
  if (!doc.contains("bounds")) return;
  const json& b = doc.at("bounds");
  if (!b.is_object()) throw InputError("\"bounds\": expected an object");
  const auto xl = bound(b, "x_min", d.nx, -1e20), xh = bound(b, "x_max", d.nx, 1e20);
  const auto ul = bound(b, "u_min", d.nu, -1e20), uh = bound(b, "u_max", d.nu, 1e20);
  const auto dl = bound(b, "du_min", d.nu, -1e20), dh = bound(b, "du_max", d.nu, 1e20);
  for (int i = 0; i < d.nu; ++i) {
    m.du_lo(i) = dl[static_cast<size_t>(i)];
    m.du_hi(i) = dh[static_cast<size_t>(i)];
  }
  for (int k = 0; k < (d.ltv ? d.N : 1); ++k) {
    for (int i = 0; i < d.nx; ++i) {
      m.x_lo(k + 1, i) = xl[static_cast<size_t>(i)];
      m.x_hi(k + 1, i) = xh[static_cast<size_t>(i)];
    }
    for (int i = 0; i < d.nu; ++i) {
      m.u_lo(k, i) = ul[static_cast<size_t>(i)];
      m.u_hi(k, i) = uh[static_cast<size_t>(i)];
    }
  }
}

// References and options.
template <typename Mpc>
void load_references_and_options(const json& doc, const Dims& d, Mpc& m) {
  if (doc.contains("reference")) {
    const json& r = doc.at("reference");
    if (!r.is_object()) throw InputError("\"reference\": expected an object");
    if (r.contains("y")) {
      const json& y = r.at("y");
      const bool staged = y.is_array() && !y.empty() && y[0].is_array();
      if (staged && static_cast<int>(y.size()) != d.N - 1) throw InputError("reference.y: expected N - 1 stages");
      for (int k = 1; k < d.N; ++k) {
        const std::vector<double> v = vec(json{{"y", staged ? y[static_cast<size_t>(k - 1)] : y}}, "y", d.ny, true);
        for (int i = 0; i < d.ny; ++i) m.y_ref(k, i) = v[static_cast<size_t>(i)];
      }
    }
    if (r.contains("x_T")) {
      const std::vector<double> v = vec(r, "x_T", d.nx, true);
      for (int i = 0; i < d.nx; ++i) m.x_T(i) = v[static_cast<size_t>(i)];
    }
    if (r.contains("u")) {
      const std::vector<double> v = vec(r, "u", d.nu, true);
      for (int k = 0; k < d.M; ++k)
        for (int i = 0; i < d.nu; ++i) m.u_ref(k, i) = v[static_cast<size_t>(i)];
    }
  }
  mpc::Options& o = m.options();
  if (doc.contains("form")) {
    const std::string f = doc.at("form").get<std::string>();
    if (f != "factored" && f != "inputs") throw InputError("\"form\": expected \"factored\" or \"inputs\"");
    o.form = f == "factored" ? mpc::Form::kFactored : mpc::Form::kInputs;
  }
  if (doc.contains("soft_state_constraints")) o.soft_state_constraints = doc.at("soft_state_constraints").get<bool>();
  if (doc.contains("slack_weight")) o.slack_weight = num(doc.at("slack_weight"), "slack_weight");
  if (doc.contains("slack_linear_weight"))
    o.slack_linear_weight = num(doc.at("slack_linear_weight"), "slack_linear_weight");
}

template <typename Mpc>
json result_json(Mpc& m, const Dims& d, mpc::Status st, mpc::Status built, double build_us, std::vector<double> times,
                 int reps) {
  json out;
  out["status"] = mpc::to_string(st);
  out["qp_status"] = hqpctl::qp::to_string(m.qp_status());
  out["build_status"] = mpc::to_string(built);
  std::vector<double> xs(static_cast<size_t>((d.N + 1) * kNx)), us(static_cast<size_t>(d.N * kNu));
  const double J = static_cast<double>(m.predict(xs.data(), kNx, us.data(), kNu));
  out["objective"] = std::isfinite(J) ? json(J) : json(nullptr);
  json U = json::array(), X = json::array();
  for (int k = 0; k < d.N; ++k) {
    json row = json::array();
    for (int i = 0; i < d.nu; ++i) row.push_back(us[static_cast<size_t>(k * kNu + i)]);
    U.push_back(row);
  }
  for (int k = 0; k <= d.N; ++k) {
    json row = json::array();
    for (int i = 0; i < d.nx; ++i) row.push_back(xs[static_cast<size_t>(k * kNx + i)]);
    X.push_back(row);
  }
  out["u0"] = U[0];
  out["u"] = U;
  out["x"] = X;
  out["iterations"] = m.iterations();
  out["unconstrained_shortcut"] = m.shortcut();
  out["variables"] = m.num_variables();
  out["rows"] = m.num_rows();
  out["form"] = m.options().form == mpc::Form::kFactored ? "factored" : "inputs";
  out["time_varying"] = d.ltv;
  out["build_time_us"] = build_us;
  std::sort(times.begin(), times.end());
  out["solve_time_us"] = times[times.size() / 2];
  if (reps > 1) {
    out["solve_time_us_median"] = times[times.size() / 2];
    out["solve_time_us_max"] = times.back();
    out["repeat"] = reps;
  }
  return out;
}

template <typename Mpc>
json solve(const json& doc, Mpc& m, int reps) {
  Dims d;
  d.ltv = doc.contains("ltv");
  d.nx = get_int(doc, "nx", -1, 1, kNx);
  d.nu = get_int(doc, "nu", -1, 1, kNu);
  d.ny = get_int(doc, "ny", d.nx, 0, kNy);
  d.N = get_int(doc, "N", -1, 1, kHorizon);
  d.M = get_int(doc, "M", d.N, 1, d.N);
  if (!m.resize(d.nx, d.nu, d.ny, d.N, d.M)) throw InputError("sizes above the capacity");
  load_model(doc, d, m);
  load_weights_and_bounds(doc, d, m);
  load_references_and_options(doc, d, m);
  const std::vector<double> x0 = vec(doc, "x0", d.nx, true);
  std::vector<double> up = vec(doc, "u_prev", d.nu, false);
  if (up.empty()) up.assign(static_cast<size_t>(d.nu), 0.0);
  std::vector<double> times;
  double build_us = 0;
  mpc::Status built = mpc::Status::kOptimal, st = mpc::Status::kNotBuilt;
  for (int r = 0; r < reps; ++r) {  // each repetition: a fresh build and a cold step
    m.qp().reset();
    const double t0 = thread_cpu_us();
    built = m.build();
    const double t1 = thread_cpu_us();
    st = built == mpc::Status::kOptimal ? m.solve(x0.data(), up.data()) : built;
    times.push_back(thread_cpu_us() - t1);
    if (r == 0) build_us = t1 - t0;
  }
  return result_json(m, d, st, built, build_us, times, reps);
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError("cannot open " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int reps = 1;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--repeat" && i + 1 < argc) {
        char* end = nullptr;
        const long r = std::strtol(argv[++i], &end, 10);
        if (!end || *end || r < 1 || r > 1000000) throw InputError("--repeat: expected a positive integer");
        reps = static_cast<int>(r);
      } else if (!a.empty() && a[0] == '-') {
        throw InputError("unknown option " + a);
      } else {
        path = a;
      }
    }
    if (path.empty()) throw InputError("usage: mpc_solve FILE.json [--repeat N]");
    json doc;
    try {
      doc = json::parse(read_file(path));
    } catch (const json::exception& e) {
      throw InputError(std::string("not JSON: ") + e.what());
    }
    if (!doc.is_object()) throw InputError("expected a JSON object");
    json out;
    try {
      if (doc.contains("ltv")) {
        auto m = std::make_unique<mpc::LinearMpc<double, LtvSize>>();
        out = solve(doc, *m, reps);
      } else {
        auto m = std::make_unique<mpc::LinearMpc<double, LtiSize>>();
        out = solve(doc, *m, reps);
      }
    } catch (const json::exception& e) {
      throw InputError(e.what());
    }
    std::printf("%s\n", out.dump().c_str());
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "mpc_solve: %s\n", e.what());
    return 2;
  }
}
