#pragma once
// The fw_control image's run options, from the emulator's command line (semihosting
// SYS_GET_CMDLINE; QEMU: -append "key=value ..."). Unknown keys are errors: a test that
// misspells a knob must not run with the default silently.
#include <cstdint>

#include "firmware/replay/frame_compare.h"

namespace hqpctl::firmware::image {

enum class RunMode : std::uint8_t {
  kHeld = 0,    // self-contained: a robot held in the stand keyframe answers every command
  kReplay = 1,  // a recording from hqp_sim: its received frames in, compare the sent ones
  kPil = 2,     // processor in the loop: CAN frames over UART 0 in SLCAN framing
};

inline constexpr unsigned kPathChars = 160;

struct ImageArgs {
  RunMode mode = RunMode::kHeld;
  char file[kPathChars] = {};            // replay: the recording
  char profile[kPathChars] = {};         // per-step instruction counts are written here (optional)
  std::uint32_t steps = 0;               // held: steps to run (0: 300); replay: at most this many (0: all)
  std::uint32_t period_us = 1000;        // the control tick, virtual microseconds ...
  std::uint32_t tick_instructions = 0;   // ... or every this many instructions (a core of
                                         // tick_instructions x rate Hz); 0: period_us
  std::uint64_t budget = 0;              // largest accepted step, instructions (0: not checked)
  std::uint32_t slow = 0;                // test knob: extra instructions per controller step ...
  std::uint32_t slow_from = 0;           // ... from this step on
  bool expect_overrun_stop = false;      // the run must end in the overrun stop (with slow)
  replay::CommandTolerance tolerance{};  // replay: codes per field (default: bit-equal)
  std::uint32_t allow_beyond = 0;        // replay: cycles that may exceed the tolerance (default none;
                                         // the first one, its joint and the largest difference are printed)
  bool pil_wfi = true;                   // pil: wait for the UART in WFI (wfi=0: poll; serial_link.h)
  char pcprof[kPathChars] = {};          // development: PC samples to this file (pc_sampler.h)
  std::uint32_t pcprof_ticks = 50;       // ... every this many 25 MHz clocks
};

// False with *error set on a malformed or unknown option.
bool parse_args(const char* command_line, ImageArgs* args, const char** error);

}  // namespace hqpctl::firmware::image
