#include "firmware/replay/frame_compare.h"

namespace hqpctl::firmware::replay {
namespace {

bool is_setpoint(const hal::CanFrame& f) {
  return f.len == 8 && f.flags == 0 && hal::classify_mit_frame(f) == hal::MitFrameKind::kCommand;
}

std::uint16_t abs_diff(std::uint16_t a, std::uint16_t b) {
  return a > b ? static_cast<std::uint16_t>(a - b) : static_cast<std::uint16_t>(b - a);
}

std::uint16_t larger(std::uint16_t a, std::uint16_t b) { return a > b ? a : b; }

bool failed(CompareStatus s) { return s >= CompareStatus::kCountDiffers; }

}  // namespace

CycleDiff compare_sent_frames(const hal::CanFrame* got, std::size_t n_got, const hal::CanFrame* reference,
                              std::size_t n_reference, const CommandTolerance& tol) {
  CycleDiff d;
  const std::size_t n = n_got < n_reference ? n_got : n_reference;
  for (std::size_t i = 0; i < n; ++i) {
    const hal::CanFrame& a = got[i];
    const hal::CanFrame& b = reference[i];
    if (hal::same_frame(a, b)) continue;
    if (d.frame < 0) {
      d.frame = static_cast<int>(i);
      d.id = b.id;
    }
    if (a.id != b.id || a.len != b.len || a.flags != b.flags || !is_setpoint(a) || !is_setpoint(b)) {
      if (!failed(d.status)) {
        d.status = CompareStatus::kFrameDiffers;
        d.frame = static_cast<int>(i);
        d.id = b.id;
      }
      continue;
    }
    const hal::MitCommandCodes ca = hal::unpack_mit_command_codes(a);
    const hal::MitCommandCodes cb = hal::unpack_mit_command_codes(b);
    const std::uint16_t diff[5] = {abs_diff(ca.p, cb.p), abs_diff(ca.v, cb.v), abs_diff(ca.kp, cb.kp),
                                   abs_diff(ca.kd, cb.kd), abs_diff(ca.t, cb.t)};
    const std::uint16_t limit[5] = {tol.p, tol.v, tol.kp, tol.kd, tol.t};
    const std::int32_t signed_diff[5] = {ca.p - cb.p, ca.v - cb.v, ca.kp - cb.kp, ca.kd - cb.kd, ca.t - cb.t};
    d.max_abs.p = larger(d.max_abs.p, diff[0]);
    d.max_abs.v = larger(d.max_abs.v, diff[1]);
    d.max_abs.kp = larger(d.max_abs.kp, diff[2]);
    d.max_abs.kd = larger(d.max_abs.kd, diff[3]);
    d.max_abs.t = larger(d.max_abs.t, diff[4]);
    bool beyond = false;
    for (int k = 0; k < 5 && !beyond; ++k) {
      if (diff[k] <= limit[k]) continue;
      beyond = true;
      if (!failed(d.status)) {
        d.status = CompareStatus::kBeyondTolerance;
        d.frame = static_cast<int>(i);
        d.id = b.id;
        d.field = static_cast<CommandField>(k + 1);
        d.code_diff = signed_diff[k];
      }
    }
    if (!beyond) {
      ++d.frames_not_equal;
      if (d.status == CompareStatus::kEqual) d.status = CompareStatus::kWithinTolerance;
    }
  }
  if (n_got != n_reference && !failed(d.status)) {
    d.status = CompareStatus::kCountDiffers;
    d.frame = static_cast<int>(n);  // the first frame only one side has
    d.id = n < n_reference ? reference[n].id : got[n].id;
  }
  return d;
}

const char* to_string(CompareStatus s) {
  switch (s) {
    case CompareStatus::kEqual:
      return "bit-equal";
    case CompareStatus::kWithinTolerance:
      return "within tolerance";
    case CompareStatus::kCountDiffers:
      return "number of frames differs";
    case CompareStatus::kFrameDiffers:
      return "frame differs";
    case CompareStatus::kBeyondTolerance:
      return "beyond tolerance";
  }
  return "?";
}

const char* to_string(CommandField f) {
  switch (f) {
    case CommandField::kNone:
      return "-";
    case CommandField::kP:
      return "q_des";
    case CommandField::kV:
      return "qd_des";
    case CommandField::kKp:
      return "kp";
    case CommandField::kKd:
      return "kd";
    case CommandField::kT:
      return "tau_ff";
  }
  return "?";
}

}  // namespace hqpctl::firmware::replay
