#include "core/hqp/status.h"

namespace hqpctl::hqp {

const char* to_string(Status s) {
  switch (s) {
    case Status::kOptimal:
      return "optimal";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kQpFailure:
      return "qp_failure";
    case Status::kInvalidInput:
      return "invalid_input";
    case Status::kInequalitiesIgnored:
      return "inequalities_ignored";
    case Status::kNotSolved:
      return "not_solved";
    case Status::kInaccurate:
      return "inaccurate";
  }
  return "unknown";
}

const char* to_string(LevelPath p) {
  switch (p) {
    case LevelPath::kSkipped:
      return "skipped";
    case LevelPath::kClosedForm:
      return "closed_form";
    case LevelPath::kFeasibilityQp:
      return "feasibility_qp";
    case LevelPath::kSlackQp:
      return "slack_qp";
    case LevelPath::kWeighted:
      return "weighted";
    case LevelPath::kKeptPrevious:
      return "kept_previous";
  }
  return "unknown";
}

}  // namespace hqpctl::hqp
