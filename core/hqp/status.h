#pragma once
// Outcome of an HQP solve and of each level. Explicit values: they cross telemetry and the
// hqp_solve output and must not shift when an entry is added.
#include <cstdint>

namespace hqpctl::hqp {

/// Outcome of the whole stack and of each level. A level that cannot be met (slacks > 0) is NOT
/// an error: that is what the hierarchy is for. Errors are only numerical failures and bad input.
/// Hierarchical mode: a level whose QP did not end optimal never changes what the levels above
/// it got. It keeps the point of the levels above (path kKeptPrevious), or a QP point that was
/// checked against every higher-priority inequality row (relative tolerance) and improves the
/// level. The levels above it stay optimal; the whole stack reports its first non-optimal level.
enum class Status : std::int8_t {
  kOptimal = 0,              ///< Every level (or this level) solved to its lexicographic optimum.
  kMaxIterations = 1,        ///< A level QP hit its iteration cap (see above: x is checked).
  kQpFailure = 2,            ///< A level QP failed: infeasible where it cannot be, numerical error,
                             ///< unbounded, nonconvex, rejected input. The level kept the point
                             ///< of the levels above.
  kInvalidInput = 3,         ///< NaN/Inf data, l > u, negative weight, sizes above capacity.
  kInequalitiesIgnored = 4,  ///< Null-space projection mode on a stack with inequality rows:
                             ///< x is the equality-only cascade, violations are reported.
  kNotSolved = 5,            ///< No solve has run yet.
  kInaccurate = 6,           ///< A level QP ended without the documented accuracy (qp kInaccurate),
                             ///< or its "optimal" point failed the check of the higher rows.
};

/// How a level was solved (hierarchical mode): the cheapest exact path that succeeded.
enum class LevelPath : std::uint8_t {
  kSkipped = 0,        ///< Empty level, or no freedom left (x fixed by higher levels).
  kClosedForm = 1,     ///< Least-squares point of the equalities meets every inequality.
  kFeasibilityQp = 2,  ///< Hard inequalities in the least-squares solution set were feasible.
  kSlackQp = 3,        ///< Full slack QP (the level's inequalities cannot all be met).
  kWeighted = 4,       ///< Part of the single weighted QP (weighted mode).
  kKeptPrevious = 5,   ///< The level's QP did not give a usable point: x is the higher levels'.
};

const char* to_string(Status s);
const char* to_string(LevelPath p);

}  // namespace hqpctl::hqp
