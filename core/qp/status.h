#pragma once
// Outcome of a QP solve and per-row active-set states. Explicit values: they cross the
// firmware's exit code / telemetry and must not shift when an entry is added.
#include <cstdint>

namespace hqpctl::qp {

enum class Status : std::int8_t {
  kOptimal = 0,         ///< Relative KKT residuals within the documented tolerances (README).
  kMaxIterations = 1,   ///< Step budget used up; x is the last iterate (finite, not trusted).
  kInfeasible = 2,      ///< No x satisfies l <= Ax <= u: ResultView::farkas, a checked certificate.
  kUnbounded = 3,       ///< Objective unbounded below: ResultView::direction (P d = 0, q'd < 0).
  kNonconvex = 4,       ///< Negative curvature on the working set with nothing in the way:
                        ///< ResultView::direction (d'Pd < 0, A_W d = 0).
  kInvalidInput = 5,    ///< NaN/Inf in data, l > u, sizes <= 0 or above capacity, null pointers.
  kNotSolved = 6,       ///< No solve has run yet.
  kNumericalError = 7,  ///< Safety net: a non-finite intermediate appeared; outputs zeroed.
  kInaccurate = 8,      ///< The method ended, but the KKT conditions of the original problem do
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
