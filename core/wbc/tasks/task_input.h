#pragma once
// What every task reads: model quantities, measured state, references, contacts, options, and
// the column layout of x = [u_dot (18); f_k (3) for each stance foot k].
#include <Eigen/Core>

#include "core/wbc/contact_schedule.h"
#include "core/wbc/wbc_dims.h"
#include "core/wbc/wbc_model_quantities.h"
#include "core/wbc/wbc_options.h"
#include "core/wbc/wbc_references.h"
#include "core/wbc/wbc_state.h"

namespace hqpctl::wbc {

template <typename Scalar>
struct TaskInput {
  const WbcModelQuantities<Scalar>* model = nullptr;
  const WbcState<Scalar>* state = nullptr;
  const WbcReferences<Scalar>* refs = nullptr;
  const ContactSchedule<Scalar>* contacts = nullptr;
  const WbcOptions<Scalar>* options = nullptr;
  /// Base orientation of the measured state (world <- base), normalized.
  Eigen::Quaternion<Scalar> base_orientation = Eigen::Quaternion<Scalar>::Identity();
  /// First column of foot k's force in x, or -1 for a swing foot (no force variable).
  int force_col[kNumFeet] = {-1, -1, -1, -1};
  /// Active number of variables: 18 + 3 * stance feet.
  int nx = kNv;
};

/// Fills base_orientation, force_col and nx from the state and the contact schedule.
template <typename Scalar>
void layout_columns(TaskInput<Scalar>& in) {
  const auto& q = in.state->q;
  in.base_orientation = Eigen::Quaternion<Scalar>(q(3), q(4), q(5), q(6)).normalized();
  int col = kNv;
  for (int k = 0; k < kNumFeet; ++k) {
    if (in.contacts->stance[k]) {
      in.force_col[k] = col;
      col += 3;
    } else {
      in.force_col[k] = -1;
    }
  }
  in.nx = col;
}

}  // namespace hqpctl::wbc
