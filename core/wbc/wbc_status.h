#pragma once
// Errors are values: what a WBC step reports. Explicit values so logs and CAN telemetry keep
// their meaning across versions.
#include <cstdint>

namespace hqpctl::wbc {

enum class WbcStatus : std::uint8_t {
  kOk = 0,
  kInvalidInput = 1,     // NaN/Inf in state, references or model quantities, bad quaternion
  kInvalidStack = 2,     // stack configuration: empty, duplicate task, too many levels/tasks
  kCapacityExceeded = 3, // rows did not fit the fixed capacity (cannot happen with a valid stack)
  kSolverFailed = 4,     // the HQP returned an error; commands fall back to damping
  kNotConfigured = 5,    // step() before a valid stack was installed
};

/// Human-readable name (for logs and test messages); never null.
const char* to_string(WbcStatus status);

}  // namespace hqpctl::wbc
