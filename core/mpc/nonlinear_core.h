#pragma once
// Linear time-varying MPC of a nonlinear model, size-erased (one compiled copy per scalar). Each
// step linearizes  x' = f(x, u)  along a trajectory (x_bar, u_bar) chosen by
// LinearizationPoint, writes the stage models in deviation coordinates
//   x~_{k+1} = A_k x~_k + B_k u~_k + c_k,   c_k = F(x_bar_k, u_bar_k) - x_bar_{k+1}
// (x~ = x - x_bar, u~ = u - u_bar) into a time-varying LinearMpc, shifts references and
// bounds by the trajectory, rebuilds and solves. Derivation: README.md.
#include <cstdint>

#include "core/mpc/condensed_core.h"
#include "core/mpc/discretize.h"
#include "core/mpc/model_view.h"
#include "core/mpc/nonlinear_model.h"
#include "core/mpc/options.h"
#include "core/mpc/status.h"

namespace hqpctl::mpc {

/// Where the model is linearized (the slides' four choices).
enum class LinearizationPoint : std::uint8_t {
  /// The previous step's optimal inputs shifted by one stage (last one repeated), re-simulated
  /// through the nonlinear model from the measured state: c_k = 0, and the linearization is
  /// accurate along the trajectory the controller is about to follow. The default. (First
  /// step, with nothing before it: u_prev held, re-simulated.)
  kPreviousSolution = 0,
  /// The measured state and the previous input, held over the horizon: one linearization
  /// for every stage (cheap; poor for long horizons).
  kMeasuredAndPreviousInput = 1,
  /// A fixed equilibrium (x_eq, u_eq) for every stage: the LTI approximation.
  kEquilibrium = 2,
  /// The desired trajectory (x_des,k, u_des,k).
  kDesiredTrajectory = 3,
};

struct NonlinearSettings {
  double dt = 0.1;  ///< discretization step [s]
  Discretization discretization = Discretization::kRk4;
  LinearizationPoint point = LinearizationPoint::kPreviousSolution;
  /// Linearize-and-solve passes per step: the second and later passes linearize around the
  /// previous pass's optimum re-simulated from the measured state (sequential QP). 1 = one QP
  /// per step (real-time iteration).
  int iterations = 1;
};

template <typename T>
struct NonlinearWorkspace {
  int nx_max = 0, nu_max = 0, ny_max = 0, horizon_max = 0;
  T* xbar = nullptr;   ///< (horizon_max + 1) x nx_max
  T* ubar = nullptr;   ///< horizon_max x nu_max
  T* usol = nullptr;   ///< horizon_max x nu_max: the last optimal inputs (absolute)
  T* xpred = nullptr;  ///< (horizon_max + 1) x nx_max: the last prediction (absolute)
  T* xnl = nullptr;    ///< (horizon_max + 1) x nx_max: nonlinear rollout of usol
  T* x_eq = nullptr;   ///< nx_max
  T* u_eq = nullptr;   ///< nu_max
  T* x_des = nullptr;  ///< (horizon_max + 1) x nx_max
  T* u_des = nullptr;  ///< horizon_max x nu_max
  // absolute references and bounds (the LinearMpc gets them shifted by the trajectory)
  T* C = nullptr;      ///< ny_max x nx_max
  T* y_ref = nullptr;  ///< horizon_max x ny_max, stage k at (k - 1)
  T* x_T = nullptr;    ///< nx_max
  T* u_ref = nullptr;  ///< horizon_max x nu_max
  T* x_lo = nullptr;
  T* x_hi = nullptr;  ///< nx_max
  T* u_lo = nullptr;
  T* u_hi = nullptr;  ///< nu_max
  T* tmp = nullptr;   ///< 2 (nx_max + nu_max)
  T* disc = nullptr;  ///< discretize_scratch_size(nx_max, nu_max)
};

template <typename T>
class NonlinearCore {
 public:
  NonlinearCore(const NonlinearWorkspace<T>& w, CondensedCore<T>* lin, const MutableModel<T>& mm)
      : w_(w), lin_(lin), mm_(mm), disc_(w.disc, w.nx_max, w.nu_max) {}

  /// One MPC step. view: the LinearMpc's model view (dimensions, weights, rate bounds; its
  /// stage pointers are this core's writable storage). u_prev may be null (= 0).
  Status step(const NonlinearModel<T>& model, const ModelView<T>& view, const NonlinearSettings& s, const Options& opt,
              const T* x_meas, const T* u_prev);

  /// Forget the previous solution (the next kPreviousSolution step starts from u_prev).
  void reset() { have_solution_ = false; }

  const T* u0() const { return w_.usol; }
  /// max_k |x_pred,k - x_nl,k|_inf: the last prediction (linearized model) against the
  /// nonlinear rollout of the same inputs from the measured state.
  T linearization_error() const { return lin_error_; }
  int qp_iterations() const { return qp_iterations_; }
  /// Per pass of the last step (pass < min(passes, kRecordedPasses)): its linearization error
  /// and max |u_pass - u_(pass-1)| over the horizon (pass 0: against the linearization inputs).
  static constexpr int kRecordedPasses = 16;
  T pass_error(int pass) const { return pass_error_[pass]; }
  T pass_step(int pass) const { return pass_step_[pass]; }

 private:
  T max_prediction_error(const NonlinearModel<T>& model, const NonlinearSettings& s, const T* x_meas);
  void linearization_trajectory(const NonlinearModel<T>& model, const NonlinearSettings& s, const T* x_meas,
                                const T* u_prev);
  void rollout(const NonlinearModel<T>& model, const NonlinearSettings& s, const T* x0, const T* u, T* x);
  void write_stages(const NonlinearModel<T>& model, const NonlinearSettings& s);

  NonlinearWorkspace<T> w_;
  CondensedCore<T>* lin_;
  MutableModel<T> mm_;
  Discretizer<T> disc_;
  int nx_ = 0, nu_ = 0, ny_ = 0, P_ = 0, M_ = 0;
  bool have_solution_ = false;
  T lin_error_ = T(0);
  int qp_iterations_ = 0;
  T pass_error_[kRecordedPasses] = {};
  T pass_step_[kRecordedPasses] = {};
};

extern template class NonlinearCore<float>;
extern template class NonlinearCore<double>;

}  // namespace hqpctl::mpc
