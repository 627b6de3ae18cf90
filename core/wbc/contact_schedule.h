#pragma once
// Which feet carry load this cycle, and how much they may carry.
//
// A stance foot gets a force variable (3 columns) and the "not accelerating" task; a swing foot
// gets no force variable at all (its force is zero by construction) and the swing-tracking task.
// load_scale in [0, 1] scales f_max of a stance foot so a user can unload a foot smoothly before
// lifting it (the paper ramps its contact limits the same way to avoid force jumps).
#include <Eigen/Core>
#include <array>

#include "core/wbc/wbc_dims.h"

namespace hqpctl::wbc {

template <typename Scalar>
struct ContactSchedule {
  std::array<bool, kNumFeet> stance{true, true, true, true};
  std::array<Scalar, kNumFeet> load_scale{Scalar(1), Scalar(1), Scalar(1), Scalar(1)};
  /// Contact normal of each foot in the world frame (flat ground: +z); need not be unit length.
  std::array<Eigen::Matrix<Scalar, 3, 1>, kNumFeet> normal{
      Eigen::Matrix<Scalar, 3, 1>::UnitZ(), Eigen::Matrix<Scalar, 3, 1>::UnitZ(), Eigen::Matrix<Scalar, 3, 1>::UnitZ(),
      Eigen::Matrix<Scalar, 3, 1>::UnitZ()};

  int num_stance() const {
    int n = 0;
    for (bool s : stance) n += s ? 1 : 0;
    return n;
  }
};

}  // namespace hqpctl::wbc
