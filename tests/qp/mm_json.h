#pragma once
// Reads one bundled Maros-Meszaros problem (tests/data/maros_meszaros, JSON form described in
// its README) into a Problem: shared by the tests that solve them. Host tests only (heap).
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/qp/problem.h"

namespace hqpctl::test {

struct MmFile {
  bool ok = false;         ///< file found, parsed, sizes within the Problem's capacity
  double r = 0.0;          ///< constant term of the objective ("r", 0 when absent)
  double reference = 0.0;  ///< published optimal objective (with r)
};

template <int N, int M>
MmFile load_mm(const char* dir, const char* name, qp::Problem<double, N, M>& p) {
  MmFile out;
  std::ifstream f(std::string(dir) + "/" + name + ".json");
  if (!f.good()) return out;
  std::stringstream ss;
  ss << f.rdbuf();
  const nlohmann::json doc = nlohmann::json::parse(ss.str(), nullptr, false);
  if (doc.is_discarded()) return out;
  const auto& q = doc["q"];
  const auto& P = doc["P"];
  const auto& A = doc["A"];
  const int n = static_cast<int>(q.size());
  const int m = static_cast<int>(A.size());
  if (!p.resize(n, m)) return out;
  for (int i = 0; i < n; ++i) {
    p.q(i) = q[static_cast<size_t>(i)].get<double>();
    for (int j = 0; j < n; ++j) p.P(i, j) = P[static_cast<size_t>(i)][static_cast<size_t>(j)].get<double>();
  }
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < n; ++j) p.A(r, j) = A[static_cast<size_t>(r)][static_cast<size_t>(j)].get<double>();
    p.l(r) = doc["l"][static_cast<size_t>(r)].get<double>();
    p.u(r) = doc["u"][static_cast<size_t>(r)].get<double>();
  }
  out.r = doc.contains("r") ? doc["r"].get<double>() : 0.0;
  out.reference = doc["reference"]["objective"].get<double>();
  out.ok = true;
  return out;
}

}  // namespace hqpctl::test
