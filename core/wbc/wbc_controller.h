#pragma once
// WbcController: one whole-body-control step per control period, allocation-free.
//
//   wbc::WbcController<double> wbc(options);              // default stack (see stack_config.h)
//   wbc.set_stack(my_stack);                              // optional: reorder/regroup levels
//   every 1 ms:
//     fill WbcModelQuantities from core/model (model_adapter.h) for the measured state
//     WbcStatus s = wbc.step(quantities, state, references, contacts, commands);
//     send commands.joint[i] to drive i (MIT mode: tau_ff, q_des, qd_des, kp, kd)
//
// step() assembles the task rows level by level (task library, tasks/tasks.h), solves the
// hierarchical QP over x = [u_dot (18); f (3 per stance foot)], and maps the solution to joint
// torques tau = M_a u_dot + h_a - J_a^T f. On any error the commands are a safe damping
// command (tau_ff = 0, kp = 0, kd = fallback_kd) and the status says why.
#include <cstdint>

#include "core/wbc/contact_schedule.h"
#include "core/wbc/joint_command.h"
#include "core/wbc/stack_config.h"
#include "core/wbc/stack_rows.h"
#include "core/wbc/stack_solver.h"
#include "core/wbc/tasks/task_input.h"
#include "core/wbc/wbc_model_quantities.h"
#include "core/wbc/wbc_options.h"
#include "core/wbc/wbc_references.h"
#include "core/wbc/wbc_solution.h"
#include "core/wbc/wbc_state.h"
#include "core/wbc/wbc_status.h"

namespace hqpctl::wbc {

/// Where step() is when it calls its phase hook (profiling on the target: firmware counts
/// instructions per phase). kAssembled: the task rows are written; kSolved: the cascade is
/// solved and the torques mapped (only on the path that returns the solution).
enum class WbcPhase : std::uint8_t { kAssembled = 0, kSolved = 1 };
struct WbcPhaseHook {
  void (*mark)(void* ctx, WbcPhase phase) = nullptr;  ///< null: no hook (one test per phase)
  void* ctx = nullptr;
};

template <typename Scalar>
class WbcController {
 public:
  explicit WbcController(const WbcOptions<Scalar>& options = WbcOptions<Scalar>(),
                         const StackConfig& stack = StackConfig::default_stack());
  WbcController(const WbcController&) = delete;  // large; the solver keeps warm-start state
  WbcController& operator=(const WbcController&) = delete;

  /// Installs a new priority stack (validated); forgets the warm start. kInvalidStack if bad
  /// (the previous stack stays installed).
  WbcStatus set_stack(const StackConfig& stack);
  const StackConfig& stack() const { return stack_; }

  WbcOptions<Scalar>& options() { return options_; }
  const WbcOptions<Scalar>& options() const { return options_; }

  /// One control step. Allocation-free; bounded time (the HQP's iteration caps).
  WbcStatus step(const WbcModelQuantities<Scalar>& model, const WbcState<Scalar>& state,
                 const WbcReferences<Scalar>& refs, const ContactSchedule<Scalar>& contacts,
                 JointCommands<Scalar>& out);

  const WbcSolution<Scalar>& solution() const { return solution_; }
  /// The rows of the last step (tests check them against independent references).
  const StackRows<Scalar>& rows() const { return rows_; }
  /// Forgets the warm start (e.g. after a fault).
  void reset() { solver_.reset(); }
  /// Called at the end of assembly and of the solve (see WbcPhase); default: none.
  void set_phase_hook(const WbcPhaseHook& hook) { hook_ = hook; }

 private:
  WbcStatus fail(WbcStatus status, const WbcState<Scalar>& state, JointCommands<Scalar>& out);

  WbcOptions<Scalar> options_;
  StackConfig stack_;
  bool stack_ok_ = false;
  StackRows<Scalar> rows_;
  StackSolver<Scalar> solver_;
  WbcSolution<Scalar> solution_;
  Eigen::Matrix<Scalar, kMaxVars, 1> x_ = Eigen::Matrix<Scalar, kMaxVars, 1>::Zero();
  WbcPhaseHook hook_{};
};

extern template class WbcController<float>;
extern template class WbcController<double>;

}  // namespace hqpctl::wbc
