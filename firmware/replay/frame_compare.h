#pragma once
// Compares the frames a controller sent in one cycle with a reference (the host's recording):
// identical bytes, or, for MIT-mode setpoint frames, the same frame with each field within a
// tolerance in codes (the drive's quantization: 16-bit position, 12-bit velocity, gains and
// torque). Everything else (ids, lengths, the enter/exit/zero frames, other frames, the number
// of frames) must be identical. Host and target: the replay image checks itself with it, and
// tests/firmware/test_replay.cpp checks it on the host.
#include <cstddef>
#include <cstdint>

#include "hal/can/can_frame.h"
#include "hal/mit/mit_codec.h"

namespace hqpctl::firmware::replay {

// Largest accepted |code difference| per field of an MIT setpoint (0 = bit-equal).
struct CommandTolerance {
  std::uint16_t p = 0, v = 0, kp = 0, kd = 0, t = 0;
};

enum class CompareStatus : std::uint8_t {
  kEqual = 0,            // every frame bit-equal
  kWithinTolerance = 1,  // same frames; some setpoint fields differ, each within tolerance
  kCountDiffers = 2,     // a different number of frames
  kFrameDiffers = 3,     // id, length, flags or a non-setpoint frame differ
  kBeyondTolerance = 4,  // a setpoint field differs by more than its tolerance
};

enum class CommandField : std::uint8_t { kNone = 0, kP = 1, kV = 2, kKp = 3, kKd = 4, kT = 5 };

struct CycleDiff {
  CompareStatus status = CompareStatus::kEqual;
  int frame = -1;                            // first frame that is not bit-equal (-1: none)
  std::uint32_t id = 0;                      // its CAN id (that of the reference when the ids differ)
  CommandField field = CommandField::kNone;  // kBeyondTolerance: the field beyond it
  std::int32_t code_diff = 0;                // got - reference in that field, codes
  hal::MitCommandCodes max_abs{};            // largest |difference| per field over the cycle, codes
  int frames_not_equal = 0;                  // setpoint frames within tolerance but not bit-equal
};

CycleDiff compare_sent_frames(const hal::CanFrame* got, std::size_t n_got, const hal::CanFrame* reference,
                              std::size_t n_reference, const CommandTolerance& tolerance);

const char* to_string(CompareStatus s);
const char* to_string(CommandField f);

}  // namespace hqpctl::firmware::replay
