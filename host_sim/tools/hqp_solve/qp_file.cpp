// QP files for hqp_solve: the loader (see qp_file.h). Host only.
#include "qp_file.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace hqpctl::tools {
namespace {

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

}  // namespace

QpLoaded load_qp(const nlohmann::json& doc, HostQpProblem& out) {
  if (!doc.is_object()) throw InputError("expected a JSON object");
  QpLoaded L;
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
  if (has_q)
    n = static_cast<int>(q.size());
  else if (has_P)
    n = static_cast<int>(P.size());
  else if (has_A && !A.empty())
    n = static_cast<int>(A[0].size());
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
  if (!doc.contains("l")) l.assign(static_cast<size_t>(m), -qp::kInfinity);
  if (!doc.contains("u")) u.assign(static_cast<size_t>(m), qp::kInfinity);
  if (static_cast<int>(l.size()) != m) throw InputError("l: expected " + std::to_string(m) + " entries");
  if (static_cast<int>(u.size()) != m) throw InputError("u: expected " + std::to_string(m) + " entries");
  if (n > kQpMaxN || m > kQpMaxM) {
    throw InputError("problem too large: n=" + std::to_string(n) + ", m=" + std::to_string(m) + " (capacity " +
                     std::to_string(kQpMaxN) + " x " + std::to_string(kQpMaxM) + ")");
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(q[static_cast<size_t>(i)])) throw InputError("q: non-finite value");
  }
  out.resize(n, m);
  L.n = n;
  L.m = m;
  L.P.assign(static_cast<size_t>(n) * static_cast<size_t>(n), 0.0);
  L.A.assign(static_cast<size_t>(m) * static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    out.q(i) = q[static_cast<size_t>(i)];
    for (int j = 0; has_P && j < n; ++j) {
      const double v = P[static_cast<size_t>(i)][static_cast<size_t>(j)];
      out.P(i, j) = v;
      L.P[static_cast<size_t>(i * n + j)] = v;
    }
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      const double v = A[static_cast<size_t>(i)][static_cast<size_t>(j)];
      out.A(i, j) = v;
      L.A[static_cast<size_t>(i * n + j)] = v;
    }
    // Large finite values stand for infinity; clamp so the solver sees its convention.
    out.l(i) = std::max(l[static_cast<size_t>(i)], -qp::kInfinity);
    out.u(i) = std::min(u[static_cast<size_t>(i)], qp::kInfinity);
    // An empty or unbounded-away row is malformed input, not a problem for the solver to
    // reject (it would print status invalid_input with exit code 0).
    if (!(out.l(i) <= out.u(i)) || out.l(i) >= qp::kInfinity || out.u(i) <= -qp::kInfinity)
      throw InputError("row " + std::to_string(i) + ": expected l <= u, l < 1e20, u > -1e20");
  }
  return L;
}

}  // namespace hqpctl::tools
