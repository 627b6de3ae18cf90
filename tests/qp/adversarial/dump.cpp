// JSON writer for failing cases (see dump.h). Hand-written: %.17g round-trips doubles.
#include "dump.h"

#include <cmath>
#include <cstdio>

namespace hqpctl::qp_adv {
namespace {

void num(std::string& s, double v) {
  if (!std::isfinite(v)) {
    s += "null";
    return;
  }
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  s += b;
}

void bound(std::string& s, double v) {
  if (std::isnan(v)) return num(s, v);
  num(s, v >= kInf ? kInf : (v <= -kInf ? -kInf : v));
}

void vec(std::string& s, const std::vector<double>& v, bool bounds = false) {
  s += '[';
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ',';
    bounds ? bound(s, v[i]) : num(s, v[i]);
  }
  s += ']';
}

void mat(std::string& s, const std::vector<double>& a, int rows, int cols) {
  s += '[';
  for (int i = 0; i < rows; ++i) {
    if (i) s += ',';
    s += '[';
    for (int j = 0; j < cols; ++j) {
      if (j) s += ',';
      num(s, a[static_cast<size_t>(i) * cols + j]);
    }
    s += ']';
  }
  s += ']';
}

std::string quoted(const std::string& t) {
  std::string s = "\"";
  for (char ch : t) {
    if (ch == '"' || ch == '\\') s += '\\';
    if (static_cast<unsigned char>(ch) >= 0x20) s += ch;
  }
  return s + "\"";
}

const char* expected_status(Truth t) {
  switch (t) {
    case Truth::kOptimal:
      return "optimal";
    case Truth::kInfeasible:
      return "infeasible";
    case Truth::kUnbounded:
      return "unbounded";
    case Truth::kNonconvex:
      return "nonconvex";
    case Truth::kInvalidInput:
      return "invalid_input";
    case Truth::kUnknown:
      return "unknown";
  }
  return "unknown";
}

void field(std::string& s, const char* k, const std::vector<double>& v) {
  if (v.empty()) return;
  s += ",\"";
  s += k;
  s += "\":";
  vec(s, v);
}

void expected(std::string& s, const Case& c, const Outcome& o, std::uint64_t campaign_seed) {
  s += ",\"expected\":{\"status\":" + quoted(expected_status(o.truth));
  s += ",\"family\":" + quoted(family_name(c.family)) + ",\"variant\":" + quoted(c.variant);
  s += ",\"campaign_seed\":" + std::to_string(campaign_seed) + ",\"index\":" + std::to_string(c.index);
  s += ",\"case_seed\":" + quoted(std::to_string(c.seed));
  s += ",\"verdict\":" + quoted(verdict_name(o.verdict)) + ",\"detail\":" + quoted(o.detail);
  s += ",\"solver_status\":" + quoted(o.status_name) + ",\"iterations\":" + std::to_string(o.iterations);
  s += ",\"prox_iterations\":" + std::to_string(o.prox_iterations);
  if (c.view.n != Case::View::kData || c.view.m != Case::View::kData || c.view.null_P || c.view.null_q ||
      c.view.null_A || c.view.null_l || c.view.null_u || c.view.over_capacity) {
    s += ",\"view\":{\"n\":" + std::to_string(c.view.n == Case::View::kData ? c.n : c.view.n) +
         ",\"m\":" + std::to_string(c.view.m == Case::View::kData ? c.m : c.view.m) + ",\"null\":" +
         quoted(std::string(c.view.null_P ? "P" : "") + (c.view.null_q ? "q" : "") + (c.view.null_A ? "A" : "") +
                (c.view.null_l ? "l" : "") + (c.view.null_u ? "u" : "")) +
         ",\"over_capacity\":" + (c.view.over_capacity ? "true" : "false") + "}";
  }
  if (c.step >= 0) {
    s += ",\"warm\":{\"step\":" + std::to_string(c.step) +
         ",\"matrices_changed\":" + (c.matrices_changed ? "true" : "false") +
         ",\"pass_unchanged\":" + (c.pass_unchanged ? "true" : "false") +
         ",\"action\":" + std::to_string(static_cast<int>(c.action)) + "}";
  }
  field(s, "x_star", c.xstar);
  field(s, "y_star", c.ystar);
  field(s, "x0", c.x0);
  field(s, "farkas", c.farkas);
  field(s, "direction", c.direction);
  field(s, "solver_x", o.x);
  field(s, "solver_y", o.y);
  s += "}";
}

}  // namespace

std::string case_json(const Case& c, const Outcome& o, std::uint64_t campaign_seed) {
  std::string s = "{\"P\":";
  mat(s, c.P, c.n, c.n);
  s += ",\"q\":";
  vec(s, c.q);
  s += ",\"r\":0";
  if (c.m > 0) {
    s += ",\"A\":";
    mat(s, c.A, c.m, c.n);
    s += ",\"l\":";
    vec(s, c.l, true);
    s += ",\"u\":";
    vec(s, c.u, true);
  }
  expected(s, c, o, campaign_seed);
  return s + "}";
}

bool write_text(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace hqpctl::qp_adv
