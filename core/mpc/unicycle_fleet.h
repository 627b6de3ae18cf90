#pragma once
// The slides' second HQP example as HQP-MPC: a fleet of N unicycles (x, y, theta; inputs v,
// omega) driven into a circle of radius r around a moving centroid reference. Every period the
// fleet is linearized along the previous optimal trajectory (shifted one stage, re-simulated
// from the measured states, RK4), and the multiple-shooting stack is
//   level 0  the linearized dynamics of every unicycle over the horizon (HqpMpc) and the input
//            limits |v| <= v_max, |omega| <= omega_max
//   level 1  minimum distance between unicycles, linearized:  n_ij . (p_i - p_j) >= d_min with
//            n_ij the unit vector between the predicted positions (only pairs predicted closer
//            than pair_activation at that stage get a row)
//   level 2  centroid reference:  (1/N) sum_i p_i(k) = p_c,des(k)
//   level 3  circle:  (p_i(k) - p_c(k)) . n_i = r,  n_i = (p_i(0) - p_c(0)) / |p_i(0) - p_c(0)|
//            (measured positions at the start of the horizon)
//   level 4  effort: v = 0, omega = 0 (weight effort_weight): what freedom is left is spent on
//            standing still rather than on arbitrary motion
// FleetCore<T> (compiled once per scalar) builds the rows through RowSink; UnicycleFleet<T, N,
// P, PairRows> owns the HqpMpc with capacities derived from N and P.
#include <cstdint>

#include "core/hqp/status.h"
#include "core/mpc/discretize.h"
#include "core/mpc/hqp_mpc.h"
#include "core/mpc/nonlinear_model.h"
#include "core/mpc/row_sink.h"

namespace hqpctl::mpc {

struct FleetSettings {
  double dt = 0.1;               ///< control period and discretization step [s]
  double radius = 1.0;           ///< r_des [m]
  double v_max = 1.0;            ///< [m/s]
  double omega_max = 2.0;        ///< [rad/s]
  double min_distance = 0.3;     ///< d_min between unicycles [m]
  double pair_activation = 1.0;  ///< a pair gets a distance row when predicted closer than this [m]
  double effort_weight = 1e-2;   ///< weight of the lowest level's rows
  Discretization discretization = Discretization::kRk4;
};

/// Formation errors at a measured state.
template <typename T>
struct FleetErrors {
  T centroid = T(0);      ///< |p_c - p_c,des(0)|
  T radius = T(0);        ///< max_i | |p_i - p_c| - r_des |
  T min_distance = T(0);  ///< min_{i<j} |p_i - p_j|
};

/// The unicycle x' = v cos(theta), y' = v sin(theta), theta' = omega, with its Jacobians.
template <typename T>
class UnicycleModel final : public NonlinearModel<T> {
 public:
  int num_states() const override { return 3; }
  int num_inputs() const override { return 2; }
  void f(const T* x, const T* u, T* xd) const override;
  bool jacobians(const T* x, const T* u, T* fx, int ldx, T* fu, int ldu) const override;
};

template <typename T>
struct FleetWorkspace {
  int n_max = 0, horizon_max = 0;
  T* xbar = nullptr;      ///< (horizon_max + 1) x 3 n_max
  T* ubar = nullptr;      ///< horizon_max x 2 n_max
  T* usol = nullptr;      ///< horizon_max x 2 n_max
  T* centroid = nullptr;  ///< (horizon_max + 1) x 2: p_c,des(k)
  T* dir = nullptr;       ///< n_max x 2: the circle directions n_i
  T* disc = nullptr;      ///< discretize_scratch_size(3, 2)
};

template <typename T>
class FleetCore {
 public:
  explicit FleetCore(const FleetWorkspace<T>& w) : w_(w), disc_(w.disc, 3, 2) {}

  /// Sizes of the step; false when out of the workspace's capacity.
  bool resize(int n, int horizon);
  /// Linearization trajectory (previous solution shifted and re-simulated from q) and the
  /// stage models of the fleet, block-diagonal per unicycle. False on non-finite q.
  bool linearize(const T* q, const FleetSettings& s, const StageModels<T>& m);
  /// Rows of levels 0 (limits, after the dynamics) to 4 through the sink. Returns the number of
  /// distance rows that did not fit (0 when the capacity sufficed).
  int add_tasks(RowSink<T>& sink, const FleetSettings& s);
  /// Optimal inputs u = u_bar + u~ from the stack's solution z.
  void finish(const T* z, bool solved);
  void reset() { have_solution_ = false; }

  const T* u0() const { return w_.usol; }
  const T* input(int k) const { return w_.usol + k * 2 * w_.n_max; }
  /// Linearization trajectory of the last step (predicted positions of the previous plan).
  const T* xbar(int k) const { return w_.xbar + k * 3 * w_.n_max; }
  T& centroid_ref(int k, int c) { return w_.centroid[k * 2 + c]; }
  int distance_rows() const { return distance_rows_; }
  FleetErrors<T> errors(const T* q, const FleetSettings& s) const;

 private:
  void add_limits(RowSink<T>& sink, const FleetSettings& s);
  int add_distances(RowSink<T>& sink, const FleetSettings& s);
  void add_formation(RowSink<T>& sink, const FleetSettings& s);
  int xi(int k, int i) const { return (k - 1) * (nx_ + nu_) + i; }  // x~_k[i], k >= 1
  int ui(int k, int i) const { return k * (nx_ + nu_) + nx_ + i; }  // u~_k[i]
  FleetWorkspace<T> w_;
  UnicycleModel<T> model_;
  Discretizer<T> disc_;
  int n_ = 0, P_ = 0, nx_ = 0, nu_ = 0;
  bool have_solution_ = false;
  int distance_rows_ = 0;
};

extern template class UnicycleModel<float>;
extern template class UnicycleModel<double>;
extern template class FleetCore<float>;
extern template class FleetCore<double>;

/// The fleet controller with fixed capacities: N unicycles, horizon P, at most PairRows
/// minimum-distance rows over the horizon.
template <typename T, int N, int P, int PairRows = N*(N - 1) / 2 * P>
class UnicycleFleet {
 public:
  // Stack capacities, derived: equalities centroid 2P + circle N P + effort 2N P; inequalities
  // input limits 2N P + distance rows.
  using Hmpc = HqpMpc<T, 3 * N, 2 * N, P, 4, 2 * P + N * P + 2 * N * P, 2 * N * P + PairRows>;

  UnicycleFleet() : core_(make_workspace()) { resize(N, P); }
  UnicycleFleet(const UnicycleFleet&) = delete;
  UnicycleFleet& operator=(const UnicycleFleet&) = delete;

  bool resize(int n, int horizon) {
    if (!core_.resize(n, horizon) || !mpc_.resize(3 * n, 2 * n, horizon)) return false;
    n_ = n;
    P_ = horizon;
    return true;
  }
  FleetSettings& settings() { return settings_; }
  /// Centroid reference p_c,des(k), k = 0 .. P (set every period).
  T& centroid_ref(int k, int c) { return core_.centroid_ref(k, c); }

  /// One period from the measured states q = (x_1, y_1, theta_1, ..., x_N, y_N, theta_N).
  hqp::Status step(const T* q) {
    if (!core_.linearize(q, settings_, mpc_.stage_models())) return hqp::Status::kInvalidInput;
    T zero[3 * N] = {};
    mpc_.begin(zero);  // the linearization starts at the measured state: x~_0 = 0
    dropped_ = core_.add_tasks(mpc_.sink(), settings_);
    const hqp::Status st = mpc_.solve();
    core_.finish(mpc_.z(), st == hqp::Status::kOptimal || st == hqp::Status::kMaxIterations);
    return st;
  }
  void reset() {
    core_.reset();
    mpc_.solver().forget_warm_start();
  }

  const T* u0() const { return core_.u0(); }  ///< (v_1, omega_1, ..., v_N, omega_N)
  const T* input(int k) const { return core_.input(k); }
  FleetErrors<T> errors(const T* q) const { return core_.errors(q, settings_); }
  int distance_rows() const { return core_.distance_rows(); }
  int dropped_distance_rows() const { return dropped_; }
  Hmpc& mpc() { return mpc_; }
  /// Predicted state of unicycle i at stage k (linearization + the step's deviation).
  T predicted(int k, int i, int c) const { return core_.xbar(k)[3 * i + c] + mpc_.x(k, 3 * i + c); }

 private:
  FleetWorkspace<T> make_workspace() {
    FleetWorkspace<T> w;
    w.n_max = N;
    w.horizon_max = P;
    w.xbar = xbar_;
    w.ubar = ubar_;
    w.usol = usol_;
    w.centroid = centroid_;
    w.dir = dir_;
    w.disc = disc_;
    return w;
  }
  FleetSettings settings_{};
  int n_ = N, P_ = P;
  int dropped_ = 0;
  T xbar_[(P + 1) * 3 * N];
  T ubar_[P * 2 * N];
  T usol_[P * 2 * N] = {};
  T centroid_[(P + 1) * 2] = {};
  T dir_[N * 2];
  T disc_[discretize_scratch_size(3, 2)];
  Hmpc mpc_;
  FleetCore<T> core_;
};

}  // namespace hqpctl::mpc
