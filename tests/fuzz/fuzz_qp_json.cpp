// libFuzzer target: hqp_solve's QP loader (host_sim/tools/hqp_solve/qp_file.h, load_qp).
//
// Input: any bytes, parsed as JSON (a parse error is the tool's exit code 2 and ends the run).
// Properties: load_qp either throws InputError / a JSON type error (the tool's exit code 2),
// or it returned a problem that the solver's input contract accepts: 1 <= n <= capacity,
// 0 <= m <= capacity, P, q, A finite, -kInfinity <= l <= u <= kInfinity; and every entry
// equals the document's value read back here (bounds clamped to +-kInfinity, missing P, q, l,
// u as documented: 0, 0, -inf, +inf).
#include <cmath>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "qp_file.h"

using namespace hqpctl;
using nlohmann::json;

namespace {

tools::HostQpProblem g_problem;  // large: static storage

double at(const json& doc, const char* key, int i, int j) {
  return doc.at(key).at(static_cast<size_t>(i)).at(static_cast<size_t>(j)).get<double>();
}
double at(const json& doc, const char* key, int i) { return doc.at(key).at(static_cast<size_t>(i)).get<double>(); }

void check(const json& doc, const tools::QpLoaded& L) {
  const int n = g_problem.n(), m = g_problem.m();
  FUZZ_CHECK(n >= 1 && n <= tools::kQpMaxN && m >= 0 && m <= tools::kQpMaxM);
  FUZZ_CHECK(L.n == n && L.m == m && std::isfinite(L.r));
  FUZZ_CHECK(static_cast<int>(L.P.size()) == n * n && static_cast<int>(L.A.size()) == m * n);
  const double inf = qp::kInfinity;
  for (int i = 0; i < n; ++i) {
    const double q = doc.contains("q") ? at(doc, "q", i) : 0.0;
    FUZZ_CHECK(std::isfinite(g_problem.q(i)) && g_problem.q(i) == q);
    for (int j = 0; j < n; ++j) {
      const double p = doc.contains("P") ? at(doc, "P", i, j) : 0.0;
      FUZZ_CHECK(std::isfinite(g_problem.P(i, j)) && g_problem.P(i, j) == p);
    }
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      FUZZ_CHECK(std::isfinite(g_problem.A(i, j)) && g_problem.A(i, j) == at(doc, "A", i, j));
    }
    const double l = doc.contains("l") ? std::fmax(-inf, std::fmin(inf, at(doc, "l", i))) : -inf;
    const double u = doc.contains("u") ? std::fmax(-inf, std::fmin(inf, at(doc, "u", i))) : inf;
    FUZZ_CHECK(g_problem.l(i) == l && g_problem.u(i) == u);
    FUZZ_CHECK(-inf <= g_problem.l(i) && g_problem.l(i) <= g_problem.u(i) && g_problem.u(i) <= inf);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  json doc;
  try {
    doc = json::parse(data, data + size);
  } catch (const json::exception&) {
    return 0;  // malformed JSON: the tool's exit code 2
  }
  tools::QpLoaded L;
  try {
    L = tools::load_qp(doc, g_problem);
  } catch (const tools::InputError&) {
    return 0;
  } catch (const json::exception&) {
    return 0;  // type errors (e.g. a string where an array is expected): exit code 2 as well
  }
  check(doc, L);
  return 0;
}
