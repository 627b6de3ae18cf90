// libFuzzer target: hqp_solve's HQP loader (host_sim/tools/hqp_solve/hqp_file.h, load_hqp).
//
// Input: any bytes, parsed as JSON (a parse error is the tool's exit code 2 and ends the run).
// Properties: load_hqp either throws HqpInputError / a JSON type error (exit code 2), or the
// stack it filled is one the solver's input contract accepts: 1 <= nx <= capacity, levels and
// rows within capacity, every matrix entry and right-hand side finite, equality weights finite
// and >= 0, inequality weights finite and > 0, -kInfinity <= lo <= hi <= kInfinity with
// lo < kInfinity and hi > -kInfinity; and it holds exactly the document's levels and rows
// (counts, A, b, C, bounds clamped to +-kInfinity, weights; missing b/d = 0, dl = -inf, w = 1).
#include <cmath>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/hqp/hqp_solver.h"
#include "fuzz_support.h"
#include "hqp_file.h"

using namespace hqpctl;
using nlohmann::json;

namespace tools = hqpctl::tools;

namespace {

tools::HostHqpStack g_stack;  // large: static storage

double clampb(double v) { return std::fmax(-hqp::kInfinity, std::fmin(hqp::kInfinity, v)); }
double get(const json& v, size_t i) { return v.at(i).get<double>(); }

void check(const json& doc) {
  const hqp::StackView<double> s = g_stack.view();
  FUZZ_CHECK(s.nx >= 1 && s.nx <= tools::kHqpMaxNx);
  const json& levels = doc.at("levels");
  FUZZ_CHECK(s.num_levels == static_cast<int>(levels.size()) && s.num_levels <= tools::kHqpMaxLevels);
  FUZZ_CHECK(s.eq_begin[s.num_levels] <= tools::kHqpMaxEq && s.in_begin[s.num_levels] <= tools::kHqpMaxIn);
  for (int p = 0; p < s.num_levels; ++p) {
    const json& L = levels.at(static_cast<size_t>(p));
    const size_t me = L.contains("A") ? L.at("A").size() : 0, mi = L.contains("C") ? L.at("C").size() : 0;
    FUZZ_CHECK(g_stack.num_eq(p) == static_cast<int>(me) && g_stack.num_in(p) == static_cast<int>(mi));
    const bool has_w = L.contains("weights");
    for (size_t i = 0; i < me; ++i) {
      const int r = s.eq_begin[p] + static_cast<int>(i);
      for (int j = 0; j < s.nx; ++j) {
        const double a = s.A[r * s.lda + j];
        FUZZ_CHECK(std::isfinite(a) && a == get(L.at("A").at(i), static_cast<size_t>(j)));
      }
      FUZZ_CHECK(std::isfinite(s.b[r]) && s.b[r] == (L.contains("b") ? get(L.at("b"), i) : 0.0));
      const double w = s.eq_weight[r];
      FUZZ_CHECK(std::isfinite(w) && w >= 0.0 && w == (has_w ? get(L.at("weights"), i) : 1.0));
    }
    for (size_t i = 0; i < mi; ++i) {
      const int r = s.in_begin[p] + static_cast<int>(i);
      for (int j = 0; j < s.nx; ++j) {
        const double c = s.C[r * s.ldc + j];
        FUZZ_CHECK(std::isfinite(c) && c == get(L.at("C").at(i), static_cast<size_t>(j)));
      }
      const double hi = clampb(L.contains("d") ? get(L.at("d"), i) : 0.0);
      const double lo = clampb(L.contains("dl") ? get(L.at("dl"), i) : -hqp::kInfinity);
      FUZZ_CHECK(s.lo[r] == lo && s.hi[r] == hi);
      FUZZ_CHECK(lo <= hi && lo < hqp::kInfinity && hi > -hqp::kInfinity);
      const bool slack_w = has_w && L.at("weights").size() == me + mi;
      const double w = s.in_weight[r];
      FUZZ_CHECK(std::isfinite(w) && w > 0.0 && w == (slack_w ? get(L.at("weights"), me + i) : 1.0));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  json doc;
  try {
    doc = json::parse(data, data + size);
  } catch (const json::exception&) {
    return 0;
  }
  try {
    tools::load_hqp(doc, g_stack);
  } catch (const tools::HqpInputError&) {
    return 0;
  } catch (const json::exception&) {
    return 0;
  }
  check(doc);
  return 0;
}
