#pragma once
// A classic CAN data frame as the bits its CRC-15 protects (ISO 11898-1), for the bus-fault
// model: which bit flips the receiver's CRC check catches and which reach the application.
//
// Bits, most significant first, without stuff bits:
//   standard: SOF, ID[10:0], RTR, IDE, r0, DLC[3:0], data, CRC[14:0]
//   extended: SOF, ID[28:18], SRR, IDE, ID[17:0], RTR, r1, r0, DLC[3:0], data, CRC[14:0]
// CRC-15: generator x^15 + x^14 + x^10 + x^8 + x^7 + x^4 + x^3 + 1 (0x4599), register 0, over
// SOF..data. Hamming distance 6 over a classic frame: every pattern of up to 5 flipped bits is
// detected. Flips of SOF, RTR, IDE, SRR, r0/r1 or the DLC change the frame's structure (the
// receiver would read the CRC at another place); the model counts them as detected (a form
// error) instead of re-parsing. Stuff bits are not modelled, so neither is CAN's known
// weakness (two flips that add/remove a stuff bit shift the frame and can pass the CRC).
#include <cstdint>
#include <random>

#include "hal/can/can_frame.h"

namespace hqpctl::sim {

inline constexpr int kMaxCanBits = 1 + 11 + 1 + 1 + 18 + 3 + 4 + 64 + 15;  // extended, 8 bytes

struct CanBitLayout {
  int total = 0;       // bits SOF..CRC end
  int data_begin = 0;  // first data bit
  int crc_begin = 0;   // first CRC bit (= bits the CRC covers)
};

// CRC-15/CAN of n bits (one bit per byte, 0 or 1).
std::uint16_t can_crc15(const std::uint8_t* bits, int n);

// The frame's bits SOF..CRC into out[0..layout.total). Remote and error frames: total = 0.
CanBitLayout can_frame_bits(const hal::CanFrame& f, std::uint8_t (&out)[kMaxCanBits]);

enum class FlipOutcome : int {
  detected = 0,    // CRC or form error: every receiver discards the frame, the sender retransmits
  undetected = 1,  // the CRC matches: the (changed) frame reaches the application
};

// Flips the bits at positions[0..n) (distinct, 0 = SOF) as a receiver samples them and checks
// the CRC; f as for flip_bits.
FlipOutcome flip_bits_at(hal::CanFrame& f, const int* positions, int n);

// Flips `flips` distinct bits (uniform over SOF..CRC) of f as a receiver would sample them and
// checks the CRC. On undetected, f holds the frame as received (identifier and data may
// differ); on detected, f is unchanged.
FlipOutcome flip_bits(hal::CanFrame& f, unsigned flips, std::mt19937_64& rng);

}  // namespace hqpctl::sim
