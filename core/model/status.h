#pragma once
// Status codes of core/model: errors are values. Every algorithm returns one of these; on a
// non-Ok status its outputs are left unchanged (never NaN) and the Data stage flags say what
// is still valid.
#include <cstdint>

namespace hqpctl::model {

enum class Status : std::uint8_t {
  kOk = 0,
  kNonFinite = 1,      ///< NaN or Inf in q, v, tau or a frame index argument's data
  kBadQuaternion = 2,  ///< free-joint quaternion with norm ~0 (cannot be normalised)
  kBadIndex = 3,       ///< frame/node index out of range
  kNotComputed = 4,    ///< a prerequisite (e.g. forward_kinematics) was not run successfully
  kSingular = 5,       ///< ABA: a joint-space or root articulated inertia is not positive definite
};

inline const char* to_string(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kNonFinite:
      return "non-finite input";
    case Status::kBadQuaternion:
      return "bad quaternion";
    case Status::kBadIndex:
      return "bad index";
    case Status::kNotComputed:
      return "prerequisite not computed";
    case Status::kSingular:
      return "singular inertia";
  }
  return "unknown";
}

}  // namespace hqpctl::model
