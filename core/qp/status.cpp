#include "core/qp/status.h"

namespace hqpctl::qp {

const char* to_string(Status s) {
  switch (s) {
    case Status::kOptimal:
      return "optimal";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kUnbounded:
      return "unbounded";
    case Status::kNonconvex:
      return "nonconvex";
    case Status::kInvalidInput:
      return "invalid_input";
    case Status::kNotSolved:
      return "not_solved";
    case Status::kNumericalError:
      return "numerical_error";
    case Status::kInaccurate:
      return "inaccurate";
  }
  return "unknown";
}

const char* to_string(ActiveState s) {
  switch (s) {
    case ActiveState::kInactive:
      return "inactive";
    case ActiveState::kLower:
      return "lower";
    case ActiveState::kUpper:
      return "upper";
    case ActiveState::kEquality:
      return "equality";
  }
  return "unknown";
}

}  // namespace hqpctl::qp
