#include "core/wbc/wbc_status.h"

namespace hqpctl::wbc {

const char* to_string(WbcStatus status) {
  switch (status) {
    case WbcStatus::kOk:
      return "ok";
    case WbcStatus::kInvalidInput:
      return "invalid_input";
    case WbcStatus::kInvalidStack:
      return "invalid_stack";
    case WbcStatus::kCapacityExceeded:
      return "capacity_exceeded";
    case WbcStatus::kSolverFailed:
      return "solver_failed";
    case WbcStatus::kNotConfigured:
      return "not_configured";
    case WbcStatus::kLowerLevelNotOptimal:
      return "lower_level_not_optimal";
  }
  return "unknown";
}

}  // namespace hqpctl::wbc
