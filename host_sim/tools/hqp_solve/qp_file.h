#pragma once
// QP files for hqp_solve (host only: heap, exceptions, JSON allowed here).
//
//   {"P": [[...]], "q": [...], "r": r, "A": [[...]], "l": [...], "u": [...]}
//
// minimize 1/2 x'Px + q'x + r subject to l <= Ax <= u (the Maros-Meszaros files of
// tests/data); P, q, r optional, A, l, u optional (no rows); n and m implied by the arrays.
// |bound| >= 1e20 is infinite (clamped to +-qp::kInfinity).
// load_qp either fills the problem (sizes within capacity, P, q, A finite, l <= u, bounds in
// [-kInfinity, kInfinity]) or throws InputError with a one-line message (the tool prints it
// and exits with code 2). The JSON library's own exceptions (type errors) may also escape.
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/qp/problem.h"

namespace hqpctl::tools {

/// Malformed input of hqp_solve (QP files, command line).
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int kQpMaxN = 300;   // host capacity: variables
inline constexpr int kQpMaxM = 1100;  // host capacity: rows
using HostQpProblem = qp::Problem<double, kQpMaxN, kQpMaxM>;

struct QpLoaded {
  int n = 0;
  int m = 0;
  double r = 0.0;
  std::vector<double> P;  // n*n row-major (for --sequence's "matrices unchanged" test)
  std::vector<double> A;  // m*n row-major
};

/// Parses one problem object into `out`. Throws InputError on anything malformed.
QpLoaded load_qp(const nlohmann::json& doc, HostQpProblem& out);

}  // namespace hqpctl::tools
