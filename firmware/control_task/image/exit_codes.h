#pragma once
// Exit codes of the fw_control image (QEMU's exit status; 0 = pass, 1 fault, 3 heap: the
// runtime's, firmware/target/semihosting.h).
#include <cstdint>

namespace hqpctl::firmware::image {

enum class ImageExit : int {
  kPass = 0,
  kBadArguments = 16,  // unknown or malformed option
  kNoIcount = 17,      // not run under -icount: instruction counts would mean nothing
  kBadRecording = 18,  // the recording cannot be read, or was made with another configuration
  kMismatch = 19,      // replay: a sent frame differs from the host's beyond the tolerance
  kOverrun = 20,       // a tick found the step still running (without the slow knob)
  kOverBudget = 21,    // a step took more instructions than budget=
  kFellBehind = 22,    // the idle context missed steps (profiles or recording not in time)
  kNotRunning = 23,    // the loop did not reach or did not keep the controller running
  kOverrunPath = 24,   // expect_overrun_stop: the stop did not happen as documented
  kLink = 25,          // pil: the serial link broke (framing errors, lockstep out of step)
};

}  // namespace hqpctl::firmware::image
