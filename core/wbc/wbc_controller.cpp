#include "core/wbc/wbc_controller.h"

#include <cmath>

#include "core/wbc/tasks/tasks.h"

namespace hqpctl::wbc {
namespace {

template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  // (x - x) == 0 is false for NaN and +-Inf; no allocation, no exceptions.
  return ((m - m).array() == (m - m).array()).all();
}

template <typename Scalar>
bool inputs_finite(const WbcModelQuantities<Scalar>& model, const WbcState<Scalar>& state,
                   const WbcReferences<Scalar>& refs, const ContactSchedule<Scalar>& contacts) {
  if (!all_finite(model.M) || !all_finite(model.h) || !all_finite(state.q) || !all_finite(state.u) ||
      !std::isfinite(model.total_mass))
    return false;
  for (int k = 0; k < kNumFeet; ++k) {
    if (!all_finite(model.J_foot[k]) || !all_finite(model.Jdot_u_foot[k]) || !all_finite(model.foot_pos[k]) ||
        !all_finite(refs.feet[k].position) || !all_finite(refs.feet[k].velocity) ||
        !all_finite(refs.feet[k].acceleration) || !all_finite(contacts.normal[k]) ||
        !std::isfinite(contacts.load_scale[k]))
      return false;
  }
  const auto& b = refs.base;
  return all_finite(b.position) && all_finite(b.velocity) && all_finite(b.acceleration) &&
         all_finite(b.orientation.coeffs()) && all_finite(b.angular_velocity) && all_finite(b.angular_acceleration) &&
         all_finite(refs.joint_position) && all_finite(refs.joint_velocity);
}

}  // namespace

template <typename Scalar>
WbcController<Scalar>::WbcController(const WbcOptions<Scalar>& options, const StackConfig& stack) : options_(options) {
  set_stack(stack);
}

template <typename Scalar>
WbcStatus WbcController<Scalar>::set_stack(const StackConfig& stack) {
  if (!stack.valid()) return WbcStatus::kInvalidStack;
  stack_ = stack;
  stack_ok_ = true;
  solver_.reset();
  return WbcStatus::kOk;
}

template <typename Scalar>
WbcStatus WbcController<Scalar>::fail(WbcStatus status, const WbcState<Scalar>& state, JointCommands<Scalar>& out) {
  const bool finite_q = all_finite(state.q);
  for (int i = 0; i < kNumJoints; ++i) {
    JointCommand<Scalar>& c = out.joint[i];
    c.tau_ff = Scalar(0);
    c.q_des = finite_q ? state.q(7 + i) : Scalar(0);
    c.qd_des = Scalar(0);
    c.kp = Scalar(0);
    c.kd = options_.fallback_kd;
  }
  out.status = status;
  solution_.status = status;
  return status;
}

template <typename Scalar>
WbcStatus WbcController<Scalar>::step(const WbcModelQuantities<Scalar>& model, const WbcState<Scalar>& state,
                                      const WbcReferences<Scalar>& refs, const ContactSchedule<Scalar>& contacts,
                                      JointCommands<Scalar>& out) {
  if (!stack_ok_) return fail(WbcStatus::kNotConfigured, state, out);
  if (!inputs_finite(model, state, refs, contacts)) return fail(WbcStatus::kInvalidInput, state, out);
  const Scalar qn = state.q.template segment<4>(3).norm();
  if (!(qn > Scalar(0.5) && qn < Scalar(2))) return fail(WbcStatus::kInvalidInput, state, out);
  if (!(refs.base.orientation.norm() > Scalar(0.5))) return fail(WbcStatus::kInvalidInput, state, out);

  TaskInput<Scalar> in;
  in.model = &model;
  in.state = &state;
  in.refs = &refs;
  in.contacts = &contacts;
  in.options = &options_;
  layout_columns(in);

  // Assemble: level by level, task by task, rows scaled by sqrt(weight).
  rows_.clear(in.nx);
  for (int p = 0; p < stack_.num_levels; ++p) {
    const LevelConfig& level = stack_.levels[p];
    for (int t = 0; t < level.num_tasks; ++t) {
      const Scalar sqrt_w = std::sqrt(static_cast<Scalar>(level.tasks[t].weight));
      const WbcStatus s = write_task(level.tasks[t].kind, in, sqrt_w, rows_);
      if (s != WbcStatus::kOk) return fail(s, state, out);
    }
    rows_.close_level();
  }
  if (hook_.mark != nullptr) hook_.mark(hook_.ctx, WbcPhase::kAssembled);

  // Solve the cascade.
  solution_.num_vars = in.nx;
  solution_.num_levels = rows_.num_levels;
  const WbcStatus solved = solver_.solve(rows_, x_.data(), solution_);
  if (solved != WbcStatus::kOk && solved != WbcStatus::kLowerLevelNotOptimal) return fail(solved, state, out);
  if (!all_finite(x_)) return fail(WbcStatus::kSolverFailed, state, out);

  // Map to torques: tau = M_a u_dot + h_a - sum_k J_{k,a}^T f_k.
  solution_.u_dot = x_.template head<kNv>();
  solution_.tau = model.M.template bottomRows<kNumJoints>() * solution_.u_dot + model.h.template tail<kNumJoints>();
  for (int k = 0; k < kNumFeet; ++k) {
    const int c = in.force_col[k];
    if (c < 0) {
      solution_.force[k].setZero();
      continue;
    }
    solution_.force[k] = x_.template segment<3>(c);
    solution_.tau -= model.J_foot[k].template rightCols<kNumJoints>().transpose() * solution_.force[k];
  }

  const Scalar dt = options_.dt;
  for (int i = 0; i < kNumJoints; ++i) {
    JointCommand<Scalar>& c = out.joint[i];
    const Scalar lim = options_.tau_max(i);
    const Scalar tau = solution_.tau(i);
    // The torque-limit task is a hard level in the default stack; the clamp only matters when a
    // user puts it lower (or a level is infeasible): the drive must never see more than tau_max.
    c.tau_ff = tau > lim ? lim : (tau < -lim ? -lim : tau);
    const Scalar qdd = solution_.u_dot(6 + i);
    const Scalar qd = state.u(6 + i);
    c.qd_des = qd + qdd * dt;
    c.q_des = state.q(7 + i) + qd * dt + Scalar(0.5) * qdd * dt * dt;
    c.kp = options_.joint_kp;
    c.kd = options_.joint_kd;
  }
  out.status = solved;
  solution_.status = solved;
  if (hook_.mark != nullptr) hook_.mark(hook_.ctx, WbcPhase::kSolved);
  return solved;
}

template class WbcController<float>;
template class WbcController<double>;

}  // namespace hqpctl::wbc
