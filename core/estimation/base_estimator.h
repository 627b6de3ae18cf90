#pragma once
// Floating-base state from an IMU and leg kinematics, for robots that stand on point feet.
//
//   orientation : a nonlinear complementary filter on SO(3) (Mahony et al.): the gyroscope
//                 integrated, its bias and the roll/pitch drift corrected by the gravity
//                 direction the accelerometer sees — after removing the base's own acceleration,
//                 which the legs measure (the low-passed derivative of the filter's velocity):
//                 a robot shifting its weight at 0.5 m/s^2 would otherwise tilt the estimate by
//                 3 degrees. Yaw is not observable from these sensors: it integrates the
//                 bias-corrected gyroscope.
//   translation : a linear Kalman filter (the structure of the MIT Cheetah 3 estimator) with
//                 state x = [p (3), v (3), f_1 .. f_N (3 each)] in world axes — base position,
//                 base velocity, foot positions. Prediction by the accelerometer rotated to the
//                 world; for every stance foot three measurements:
//                     f_i - p = R r_i                    (the foot where kinematics puts it)
//                     v       = -R (w x r_i + rdot_i)    (a stance foot does not move)
//                     e_z' f_i = ground_height           (it stands on the ground)
//                 with r_i, rdot_i the foot position and velocity relative to the base, in base
//                 axes, from joint angles and rates. Swing feet get a large process noise and
//                 no measurement, so a foot that lands is re-anchored where it lands.
// Coordinates as core/model and MuJoCo: v is the base origin's velocity in world axes, w the
// angular velocity in base axes, quaternion w x y z.
//
// BaseEstimator<T, MaxFeet>: fixed-size storage (state 6 + 3 MaxFeet), no heap, float and
// double. The number of feet is the template capacity (every foot has its slot; a foot out of
// contact simply has no measurement).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace hqpctl::estimation {

enum class EstimatorStatus : std::uint8_t {
  kOk = 0,
  kInvalidInput = 1,    ///< non-finite sample, dt <= 0 or a bad foot count: state unchanged
  kNotInitialized = 2,  ///< update() before init()
  kDiverged = 3,        ///< the covariance lost finiteness or symmetry: re-initialise
};

const char* to_string(EstimatorStatus s);

template <typename T>
struct EstimatorOptions {
  T ground_height = T(0);  ///< m, world z of the (flat) ground
  T gravity = T(9.81);     ///< m/s^2, along -z
  // Attitude filter gains on the gravity error: proportional (1/s) and integral (bias, 1/s^2).
  // The error dynamics are second order, e'' + kp e' + ki e = 0: kp = 2, ki = 0.5 give a time
  // constant of ~1 s for a start-up tilt and ~4 s for the gyroscope bias, while keeping a push's
  // non-gravity acceleration from tilting the estimate much before the trust band cuts it off.
  T attitude_kp = T(2.0);
  T attitude_ki = T(0.5);
  // The accelerometer (less the legs' base acceleration) corrects the attitude while its norm
  // is within this fraction of g, with a weight (1 - d^2)^2, d = deviation / band.
  T accel_trust_band = T(0.05);
  // Time constant of the low-pass on the base acceleration removed from the accelerometer.
  T accel_filter_tau = T(0.005);
  // Noise densities (continuous time, per sqrt(s)) and measurement deviations.
  T accel_noise = T(0.5);                ///< m/s^2 / sqrt(Hz), drives v
  T position_noise = T(1e-3);            ///< m / sqrt(s) on p (model error)
  T stance_foot_noise = T(2e-3);         ///< m / sqrt(s): a stance foot creeps this much at most
  T swing_foot_noise = T(10.0);          ///< m / sqrt(s): a swing foot can be anywhere
  T kinematic_position_sigma = T(3e-3);  ///< m, f_i - p = R r_i
  T kinematic_velocity_sigma = T(0.01);  ///< m/s, v = -R (w x r_i + rdot_i)
  T foot_height_sigma = T(2e-3);         ///< m, foot on the ground
};

/// One sample: IMU and kinematics at the same instant.
template <typename T, int MaxFeet>
struct EstimatorInput {
  Eigen::Matrix<T, 3, 1> gyro = Eigen::Matrix<T, 3, 1>::Zero();                  ///< rad/s, base axes
  Eigen::Matrix<T, 3, 1> accel = Eigen::Matrix<T, 3, 1>::Zero();                 ///< specific force, m/s^2, base axes
  Eigen::Matrix<T, 3, MaxFeet> foot_rel = Eigen::Matrix<T, 3, MaxFeet>::Zero();  ///< r_i
  Eigen::Matrix<T, 3, MaxFeet> foot_rel_vel = Eigen::Matrix<T, 3, MaxFeet>::Zero();  ///< rdot_i
  bool stance[MaxFeet] = {};
  T dt = T(1e-3);
};

template <typename T, int MaxFeet>
class BaseEstimator {
 public:
  static constexpr int kStates = 6 + 3 * MaxFeet;
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  using StateVector = Eigen::Matrix<T, kStates, 1>;
  using Covariance = Eigen::Matrix<T, kStates, kStates>;

  explicit BaseEstimator(const EstimatorOptions<T>& options = EstimatorOptions<T>()) : opt_(options) {}

  /// Starts from a known base pose (velocity zero) and the current foot kinematics: the feet
  /// begin where the kinematics puts them.
  EstimatorStatus init(const Vec3& position, const Eigen::Quaternion<T>& orientation,
                       const EstimatorInput<T, MaxFeet>& sample);
  /// One period: attitude, prediction, the stance feet's measurements.
  EstimatorStatus update(const EstimatorInput<T, MaxFeet>& sample);

  Vec3 position() const { return x_.template head<3>(); }
  Vec3 velocity() const { return x_.template segment<3>(3); }  ///< world axes
  Vec3 foot(int i) const { return x_.template segment<3>(6 + 3 * i); }
  const Eigen::Quaternion<T>& orientation() const { return q_; }
  Vec3 angular_velocity() const { return omega_; }  ///< base axes, gyro minus bias
  Vec3 gyro_bias() const { return bias_; }
  const Covariance& covariance() const { return P_; }
  bool initialized() const { return initialized_; }
  const EstimatorOptions<T>& options() const { return opt_; }

 private:
  static bool finite(const EstimatorInput<T, MaxFeet>& s);
  void update_attitude(const EstimatorInput<T, MaxFeet>& s);
  void predict(const EstimatorInput<T, MaxFeet>& s);
  void correct_foot(int i, const EstimatorInput<T, MaxFeet>& s);

  EstimatorOptions<T> opt_;
  StateVector x_ = StateVector::Zero();
  Covariance P_ = Covariance::Identity();
  Eigen::Quaternion<T> q_ = Eigen::Quaternion<T>::Identity();
  Vec3 bias_ = Vec3::Zero();
  Vec3 omega_ = Vec3::Zero();
  Vec3 accel_world_ = Vec3::Zero();  // low-passed d/dt of the velocity estimate
  bool initialized_ = false;
};

extern template class BaseEstimator<float, 4>;
extern template class BaseEstimator<double, 4>;

}  // namespace hqpctl::estimation
