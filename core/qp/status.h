#pragma once
// Outcome of a QP solve and per-row active-set states. Explicit values: they cross the
// firmware's exit code / telemetry and must not shift when an entry is added.
#include <cstdint>

namespace hqpctl::qp {

enum class Status : std::int8_t {
  kOptimal = 0,        ///< KKT conditions hold within the stated tolerances.
  kMaxIterations = 1,  ///< Iteration cap hit; x is the last dual-feasible iterate (finite).
  kInfeasible = 2,     ///< No x satisfies l <= Ax <= u (dual step unbounded, no row to drop).
  kUnbounded = 3,      ///< Objective unbounded below along a recession direction (P d = 0, q'd < 0).
  kNonconvex = 4,      ///< P has a clearly negative eigenvalue (Cholesky of P + rho I fails).
  kInvalidInput = 5,   ///< NaN/Inf in data, l > u, sizes <= 0 or above capacity, null pointers.
  kNotSolved = 6,      ///< No solve has run yet.
  kNumericalError = 7, ///< Safety net: a non-finite intermediate appeared; outputs zeroed.
  kInaccurate = 8,     ///< The method ended, but the KKT conditions of the original problem do
                       ///< not hold to the documented relative tolerances (x, y are the best
                       ///< iterate found: finite; kkt says how far off). Not an error the caller
                       ///< can ignore: treat as "not optimal".
};

/// State of one constraint row in the result / working set.
enum class ActiveState : std::uint8_t {
  kInactive = 0,  ///< Not in the working set (y = 0).
  kLower = 1,     ///< Row at its lower bound, a_i x = l_i (y_i <= 0).
  kUpper = 2,     ///< Row at its upper bound, a_i x = u_i (y_i >= 0).
  kEquality = 3,  ///< l_i == u_i (y_i of any sign); reported for every equality row.
};

/// Lower-case name, as printed by hqp_solve: "optimal", "max_iterations", ...
const char* to_string(Status s);
const char* to_string(ActiveState s);

}  // namespace hqpctl::qp
