// HQP files for hqp_solve (host only: heap, exceptions, JSON allowed here).
//
//   {"nx": n, "levels": [{"A": [[...]], "b": [...], "C": [[...]], "d": [...], "weights": [...]}, ...]}
//
// Level p: equalities A x - b = v (minimize |v|^2), inequalities C x - d <= w (minimize |w|^2),
// highest priority first. Any of A/b, C/d, weights may be missing (missing b or d = zeros).
// "weights" has one entry per equality row, or per equality row followed by one per inequality
// row (slack weights). Optional two-sided rows: "dl" (lower bounds, same length as d) gives
// dl <= C x <= d. |bound| >= 1e20 is infinite. "nx" may be omitted when a row implies it.
// Output: {"status", "x", "levels": [{"eq_residual_sq", "ineq_violation_sq", "iterations",
// "status", "path", "rank", "rank_deficient"}], "solve_time_us", "mode"}.
// Structural errors (non-numbers, wrong sizes, over capacity, dl > d, negative weights,
// inequality weights of 0): one stderr line, exit code 2.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/hqp/hqp_solver.h"
#include "hqp_file.h"

namespace hqpctl::tools {
namespace {

using HostHqp = hqp::HqpSolver<double, kHqpMaxNx, kHqpMaxLevels, kHqpMaxEq, kHqpMaxIn>;
constexpr int kNx = kHqpMaxNx;
constexpr int kNl = kHqpMaxLevels;
constexpr int kMe = kHqpMaxEq;
constexpr int kMi = kHqpMaxIn;

// Large: static storage. One solver for the whole run, so --sequence warm-starts.
HostHqpStack g_stack;
HostHqp g_hqp;

double num(const nlohmann::json& v, const std::string& what) {
  if (!v.is_number()) throw HqpInputError(what + ": expected a number");
  const double d = v.get<double>();
  if (std::isnan(d)) throw HqpInputError(what + ": NaN");
  return d;
}

std::vector<double> vec_of(const nlohmann::json& lev, const char* key, const std::string& where) {
  const nlohmann::json& v = lev.at(key);
  if (!v.is_array()) throw HqpInputError(where + key + ": expected an array of numbers");
  std::vector<double> out;
  out.reserve(v.size());
  for (const auto& e : v) out.push_back(num(e, where + key));
  return out;
}

std::vector<std::vector<double>> mat_of(const nlohmann::json& lev, const char* key, const std::string& where) {
  const nlohmann::json& v = lev.at(key);
  if (!v.is_array()) throw HqpInputError(where + key + ": expected an array of rows");
  std::vector<std::vector<double>> out;
  for (const auto& row : v) {
    if (!row.is_array()) throw HqpInputError(where + key + ": expected an array of rows");
    std::vector<double> r;
    for (const auto& e : row) r.push_back(num(e, where + key));
    out.push_back(std::move(r));
  }
  return out;
}

double clamp_bound(double v) { return std::max(-hqp::kInfinity, std::min(hqp::kInfinity, v)); }

}  // namespace

void load_hqp(const nlohmann::json& doc, HostHqpStack& stack) {
  if (!doc.is_object()) throw HqpInputError("expected a JSON object");
  const nlohmann::json& levels = doc.at("levels");
  if (!levels.is_array()) throw HqpInputError("levels: expected an array of level objects");
  int nx = -1;
  if (doc.contains("nx")) {
    const nlohmann::json& v = doc.at("nx");
    if (!v.is_number_integer() || v.get<long long>() < 1) throw HqpInputError("nx: expected a positive integer");
    if (v.get<long long>() > kNx)
      throw HqpInputError("nx: " + std::to_string(v.get<long long>()) + " above capacity " + std::to_string(kNx));
    nx = static_cast<int>(v.get<long long>());
  }
  // first pass: parse everything (so nx can be implied by any row)
  struct Parsed {
    std::vector<std::vector<double>> A, C;
    std::vector<double> b, d, dl, w;
    bool has_b = false, has_d = false, has_dl = false, has_w = false;
  };
  std::vector<Parsed> ps;
  int li = 0;
  for (const auto& lev : levels) {
    const std::string where = "levels[" + std::to_string(li) + "].";
    if (!lev.is_object()) throw HqpInputError("levels[" + std::to_string(li) + "]: expected an object");
    Parsed p;
    if (lev.contains("A")) p.A = mat_of(lev, "A", where);
    if (lev.contains("C")) p.C = mat_of(lev, "C", where);
    if ((p.has_b = lev.contains("b"))) p.b = vec_of(lev, "b", where);
    if ((p.has_d = lev.contains("d"))) p.d = vec_of(lev, "d", where);
    if ((p.has_dl = lev.contains("dl"))) p.dl = vec_of(lev, "dl", where);
    if ((p.has_w = lev.contains("weights"))) p.w = vec_of(lev, "weights", where);
    if (nx < 0 && !p.A.empty()) nx = static_cast<int>(p.A[0].size());
    if (nx < 0 && !p.C.empty()) nx = static_cast<int>(p.C[0].size());
    ps.push_back(std::move(p));
    ++li;
  }
  if (nx < 1) throw HqpInputError("nx: missing and not implied by any row");
  if (nx > kNx) throw HqpInputError("nx: " + std::to_string(nx) + " above capacity " + std::to_string(kNx));
  if (static_cast<int>(ps.size()) > kNl)
    throw HqpInputError("levels: " + std::to_string(ps.size()) + " above capacity " + std::to_string(kNl));
  stack.reset(nx);
  int total_eq = 0, total_in = 0;
  for (size_t p = 0; p < ps.size(); ++p) {
    const Parsed& P = ps[p];
    const std::string where = "levels[" + std::to_string(p) + "].";
    const size_t me = P.A.size(), mi = P.C.size();
    for (const auto& r : P.A)
      if (static_cast<int>(r.size()) != nx)
        throw HqpInputError(where + "A: expected " + std::to_string(nx) + " columns");
    for (const auto& r : P.C)
      if (static_cast<int>(r.size()) != nx)
        throw HqpInputError(where + "C: expected " + std::to_string(nx) + " columns");
    if (P.has_b && P.b.size() != me) throw HqpInputError(where + "b: expected " + std::to_string(me) + " entries");
    if (P.has_d && P.d.size() != mi) throw HqpInputError(where + "d: expected " + std::to_string(mi) + " entries");
    if (P.has_dl && P.dl.size() != mi) throw HqpInputError(where + "dl: expected " + std::to_string(mi) + " entries");
    if (P.has_w && P.w.size() != me && P.w.size() != me + mi)
      throw HqpInputError(where + "weights: expected " + std::to_string(me) + " or " + std::to_string(me + mi) +
                          " entries");
    total_eq += static_cast<int>(me);
    total_in += static_cast<int>(mi);
    if (total_eq > kMe || total_in > kMi)
      throw HqpInputError("too many rows: capacity " + std::to_string(kMe) + " equality and " + std::to_string(kMi) +
                          " inequality rows");
    stack.add_level();
    for (size_t i = 0; i < me; ++i) {
      for (double v : P.A[i])
        if (!std::isfinite(v)) throw HqpInputError(where + "A: non-finite value");
      const double b = P.has_b ? P.b[i] : 0.0;
      if (!std::isfinite(b)) throw HqpInputError(where + "b: non-finite value");
      const double w = P.has_w ? P.w[i] : 1.0;
      if (!(std::isfinite(w) && w >= 0.0)) throw HqpInputError(where + "weights: expected >= 0 for equality rows");
      double* a = stack.add_equality(b, w);
      for (int j = 0; j < nx; ++j) a[j] = P.A[i][static_cast<size_t>(j)];
    }
    for (size_t i = 0; i < mi; ++i) {
      for (double v : P.C[i])
        if (!std::isfinite(v)) throw HqpInputError(where + "C: non-finite value");
      const double hi = clamp_bound(P.has_d ? P.d[i] : 0.0);
      const double lo = clamp_bound(P.has_dl ? P.dl[i] : -hqp::kInfinity);
      const double w = P.has_w && P.w.size() == me + mi ? P.w[me + i] : 1.0;
      // The solver's contract (kInvalidInput otherwise): a non-empty row, a positive slack weight.
      if (!(lo <= hi) || lo >= hqp::kInfinity || hi <= -hqp::kInfinity)
        throw HqpInputError(where + "dl, d: expected dl <= d, dl < 1e20, d > -1e20");
      if (!(std::isfinite(w) && w > 0.0)) throw HqpInputError(where + "weights: expected > 0 for inequality rows");
      double* c = stack.add_inequality(lo, hi, w);
      for (int j = 0; j < nx; ++j) c[j] = P.C[i][static_cast<size_t>(j)];
    }
  }
}

namespace {

hqp::Mode parse_mode(const std::string& m) {
  if (m == "weighted") return hqp::Mode::kWeighted;
  if (m == "nullspace") return hqp::Mode::kNullspaceProjection;
  return hqp::Mode::kHierarchical;
}

// Everything Matrices::kUnchanged promises to be the previous solve's: the layout, A, C and the
// weights (not b, lo, hi).
std::vector<double> matrices_of(const HostHqpStack& stack) {
  const hqp::StackView<double> v = stack.view();
  std::vector<double> m{static_cast<double>(v.nx), static_cast<double>(v.num_levels)};
  for (int p = 0; p <= v.num_levels; ++p) {
    m.push_back(v.eq_begin[p]);
    m.push_back(v.in_begin[p]);
  }
  for (int i = 0; i < v.total_eq(); ++i) {
    m.insert(m.end(), v.A + i * v.lda, v.A + i * v.lda + v.nx);
    m.push_back(v.eq_weight != nullptr ? v.eq_weight[i] : 1.0);
  }
  for (int i = 0; i < v.total_in(); ++i) {
    m.insert(m.end(), v.C + i * v.ldc, v.C + i * v.ldc + v.nx);
    m.push_back(v.in_weight != nullptr ? v.in_weight[i] : 1.0);
  }
  return m;
}

nlohmann::json result(double time_us, const std::string& mode) {
  nlohmann::json out;
  out["status"] = hqp::to_string(g_hqp.status());
  const int nx = g_stack.nx();
  out["x"] = std::vector<double>(g_hqp.x(), g_hqp.x() + nx);
  nlohmann::json lv = nlohmann::json::array();
  for (int p = 0; p < g_stack.num_levels(); ++p) {
    const auto& L = g_hqp.level(p);
    lv.push_back({{"eq_residual_sq", L.eq_residual_sq},
                  {"ineq_violation_sq", L.ineq_violation_sq},
                  {"iterations", L.iterations},
                  {"status", hqp::to_string(L.status)},
                  {"path", hqp::to_string(L.path)},
                  {"rank", L.rank},
                  {"rank_deficient", L.rank_deficient},
                  {"nullspace_dim", L.nullspace_dim}});
  }
  out["levels"] = lv;
  out["solve_time_us"] = time_us;
  out["mode"] = mode;
  return out;
}

}  // namespace

int run_hqp_file(const nlohmann::json& doc, const ToolOptions& opts) {
  try {
    load_hqp(doc, g_stack);
  } catch (const HqpInputError& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "hqp_solve: %s: %s\n", opts.path.c_str(), e.what());
    return 2;
  } catch (const nlohmann::json::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "hqp_solve: %s: %s\n", opts.path.c_str(), e.what());
    return 2;
  }
  g_hqp.options().mode = parse_mode(opts.mode);
  const int reps = opts.repeat > 0 ? opts.repeat : 1;
  std::vector<double> times;
  static bool touched = false;
  if (!opts.sequence || !touched) {
    // Untimed first solve: the first touch of the large static workspace costs page faults
    // (~1 ms), which is not the algorithm's time. The timed solves below are cold again
    // (single files) or start the warm sequence from scratch.
    g_hqp.solve(g_stack);
    g_hqp.forget_warm_start();
    touched = true;
  }
  // Sequences: only the caller knows whether the matrices changed; the tool checks by comparing
  // with the previous line's, and says kUnchanged when they are the same.
  static std::vector<double> previous;
  std::vector<double> current = opts.sequence ? matrices_of(g_stack) : std::vector<double>{};
  const bool unchanged = opts.sequence && current == previous;
  for (int k = 0; k < reps; ++k) {
    if (!opts.sequence) g_hqp.forget_warm_start();  // single files: cold; sequences: warm
    const double t0 = thread_cpu_time_us();
    g_hqp.solve(g_stack, unchanged ? hqp::Matrices::kUnchanged : hqp::Matrices::kChanged);
    times.push_back(thread_cpu_time_us() - t0);
  }
  previous.swap(current);
  nlohmann::json out = result(times.front(), opts.mode);
  if (opts.sequence) out["matrices_unchanged"] = unchanged;
  if (opts.repeat > 0) {
    std::vector<double> s = times;
    std::sort(s.begin(), s.end());
    const size_t mid = s.size() / 2;
    const double median = s.size() % 2 ? s[mid] : 0.5 * (s[mid - 1] + s[mid]);
    out["solve_time_us"] = median;
    out["solve_time_us_median"] = median;
    out["solve_time_us_max"] = s.back();
    out["repeat"] = reps;
  }
  std::printf("%s\n", out.dump().c_str());
  return 0;
}

}  // namespace hqpctl::tools
