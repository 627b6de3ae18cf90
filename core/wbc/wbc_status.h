#pragma once
// Errors are values: what a WBC step reports. Explicit values so logs and CAN telemetry keep
// their meaning across versions.
#include <cstdint>

namespace hqpctl::wbc {

enum class WbcStatus : std::uint8_t {
  kOk = 0,
  kInvalidInput = 1,      // NaN/Inf in state, references or model quantities, bad quaternion
  kInvalidStack = 2,      // stack configuration: empty, duplicate task, too many levels/tasks
  kCapacityExceeded = 3,  // rows did not fit the fixed capacity (cannot happen with a valid stack)
  kSolverFailed = 4,      // the HQP returned an error; commands fall back to damping
  kNotConfigured = 5,     // step() before a valid stack was installed
  // Commands ARE valid: a level below the first did not reach its optimum (QP iteration cap or
  // failure); the HQP kept the solution of the levels above it, so dynamics, torque limits and
  // friction (the default first level) still hold. Count these; do not stop the robot for one.
  kLowerLevelNotOptimal = 6,
};

/// Human-readable name (for logs and test messages); never null.
const char* to_string(WbcStatus status);

}  // namespace hqpctl::wbc
