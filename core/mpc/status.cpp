#include "core/mpc/status.h"

namespace hqpctl::mpc {

const char* to_string(Status s) {
  switch (s) {
    case Status::kOptimal:
      return "optimal";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kInvalidInput:
      return "invalid_input";
    case Status::kNotPositiveDefinite:
      return "not_positive_definite";
    case Status::kQpFailure:
      return "qp_failure";
    case Status::kNotBuilt:
      return "not_built";
    case Status::kInaccurate:
      return "inaccurate";
  }
  return "unknown";
}

Status from_qp(qp::Status s) {
  switch (s) {
    case qp::Status::kOptimal:
      return Status::kOptimal;
    case qp::Status::kMaxIterations:
      return Status::kMaxIterations;
    case qp::Status::kInfeasible:
      return Status::kInfeasible;
    case qp::Status::kInvalidInput:
      return Status::kInvalidInput;
    case qp::Status::kNonconvex:
      return Status::kNotPositiveDefinite;
    case qp::Status::kInaccurate:
      return Status::kInaccurate;
    case qp::Status::kUnbounded:
    case qp::Status::kNotSolved:
    case qp::Status::kNumericalError:
      return Status::kQpFailure;
  }
  return Status::kQpFailure;
}

}  // namespace hqpctl::mpc
