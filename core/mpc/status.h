#pragma once
// Outcome of an MPC build or step. Explicit values: they cross telemetry, the firmware images'
// exit codes and the mpc_solve output, and must not shift when an entry is added.
#include <cstdint>

#include "core/qp/status.h"

namespace hqpctl::mpc {

enum class Status : std::int8_t {
  kOptimal = 0,              ///< The QP (or the exact unconstrained shortcut) is optimal.
  kMaxIterations = 1,        ///< The QP hit its iteration cap; the inputs are finite, not optimal.
  kInfeasible = 2,           ///< Hard constraints cannot all hold (core/qp's checked certificate).
  kInvalidInput = 3,         ///< NaN/Inf data, lower > upper bound, sizes above capacity or
                             ///< inconsistent (M > P, horizon < 1), negative weights.
  kNotPositiveDefinite = 4,  ///< Factored form: a stage Hessian R + B'P B (D_k) is not positive
                             ///< definite, so the condensed Hessian is not either (use the
                             ///< input form, which hands semidefinite problems to core/qp).
  kQpFailure = 5,            ///< core/qp ended otherwise (numerical error, unbounded, nonconvex).
  kNotBuilt = 6,             ///< solve() before a successful build().
  kInaccurate = 7,           ///< core/qp: the method ended but its KKT check failed
                             ///< (qp::Status::kInaccurate); not optimal.
};

const char* to_string(Status s);

/// How a core/qp status reads as an MPC status.
Status from_qp(qp::Status s);

}  // namespace hqpctl::mpc
