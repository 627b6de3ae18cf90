#include "core/estimation/base_estimator.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace hqpctl::estimation {

const char* to_string(EstimatorStatus s) {
  switch (s) {
    case EstimatorStatus::kOk:
      return "ok";
    case EstimatorStatus::kInvalidInput:
      return "invalid input";
    case EstimatorStatus::kNotInitialized:
      return "not initialized";
    case EstimatorStatus::kDiverged:
      return "diverged";
  }
  return "unknown";
}

namespace {
template <typename T>
Eigen::Matrix<T, 3, 3> skew(const Eigen::Matrix<T, 3, 1>& a) {
  Eigen::Matrix<T, 3, 3> S;
  S << T(0), -a.z(), a.y(), a.z(), T(0), -a.x(), -a.y(), a.x(), T(0);
  return S;
}
}  // namespace

template <typename T, int N>
bool BaseEstimator<T, N>::finite(const EstimatorInput<T, N>& s) {
  // (x - x) == 0 is false for NaN and Inf alike.
  const T sum = s.gyro.sum() + s.accel.sum() + s.foot_rel.sum() + s.foot_rel_vel.sum() + s.dt;
  return (sum - sum) == T(0);
}

template <typename T, int N>
EstimatorStatus BaseEstimator<T, N>::init(const Vec3& position, const Eigen::Quaternion<T>& orientation,
                                          const EstimatorInput<T, N>& s) {
  const T qn = orientation.norm();
  if (!finite(s) || !(qn > T(0.5) && qn < T(2)) || !((position - position).array() == T(0)).all()) {
    return EstimatorStatus::kInvalidInput;
  }
  q_ = orientation.normalized();
  bias_.setZero();
  omega_ = s.gyro;
  accel_world_.setZero();
  const Eigen::Matrix<T, 3, 3> R = q_.toRotationMatrix();
  x_.setZero();
  x_.template head<3>() = position;
  for (int i = 0; i < N; ++i) x_.template segment<3>(6 + 3 * i) = position + R * s.foot_rel.col(i);
  // Start: pose known to ~1 cm, velocity to ~0.1 m/s, feet to the kinematic accuracy.
  P_.setZero();
  P_.diagonal().template head<3>().setConstant(T(1e-4));
  P_.diagonal().template segment<3>(3).setConstant(T(1e-2));
  P_.diagonal().template tail<3 * N>().setConstant(T(1e-4));
  initialized_ = true;
  return EstimatorStatus::kOk;
}

// Mahony's complementary filter: the measured "up" direction (accelerometer, normalised) against
// the predicted one (R^T e_z); their cross product is the rotation error in base axes.
template <typename T, int N>
void BaseEstimator<T, N>::update_attitude(const EstimatorInput<T, N>& s) {
  Vec3 correction = Vec3::Zero();
  // f = R^T (a - g): what is left after R^T a is gravity's direction, "up" in base axes.
  const Vec3 up = s.accel - q_.conjugate() * accel_world_;
  const T a = up.norm();
  // Trust falls smoothly from 1 (|up| = g) to 0 at the band's edge, so a contact's short
  // acceleration spike (not in the legs' low-passed estimate) moves the attitude little.
  const T dev = (a - opt_.gravity) / (opt_.accel_trust_band * opt_.gravity);
  const T trust = dev * dev < T(1) ? (T(1) - dev * dev) * (T(1) - dev * dev) : T(0);
  if (trust > T(0)) {
    const Vec3 up_measured = up / a;
    const Vec3 up_predicted = q_.conjugate() * Vec3::UnitZ();
    const Vec3 e = trust * up_measured.cross(up_predicted);
    bias_ -= opt_.attitude_ki * e * s.dt;
    correction = opt_.attitude_kp * e;
  }
  omega_ = s.gyro - bias_;
  const Vec3 w = omega_ + correction;
  // Exact integration of a constant rate over dt: q <- q * exp(w dt / 2).
  const T angle = w.norm() * s.dt;
  Eigen::Quaternion<T> dq = Eigen::Quaternion<T>::Identity();
  if (angle > T(0)) dq = Eigen::Quaternion<T>(Eigen::AngleAxis<T>(angle, w.normalized()));
  q_ = (q_ * dq).normalized();
}

template <typename T, int N>
void BaseEstimator<T, N>::predict(const EstimatorInput<T, N>& s) {
  const T dt = s.dt;
  const Vec3 a = q_ * s.accel - opt_.gravity * Vec3::UnitZ();  // world acceleration
  x_.template head<3>() += x_.template segment<3>(3) * dt + T(0.5) * dt * dt * a;
  x_.template segment<3>(3) += a * dt;
  // P <- F P F' + Q with F = I except dp/dv = dt I: only the p rows/columns change.
  P_.template topRows<3>() += dt * P_.template middleRows<3>(3);
  P_.template leftCols<3>() += dt * P_.template middleCols<3>(3);
  const T qa = opt_.accel_noise * opt_.accel_noise * dt;
  for (int k = 0; k < 3; ++k) {
    P_(k, k) += opt_.position_noise * opt_.position_noise * dt + qa * dt * dt / T(3);
    P_(k, 3 + k) += qa * dt / T(2);
    P_(3 + k, k) += qa * dt / T(2);
    P_(3 + k, 3 + k) += qa;
  }
  for (int i = 0; i < N; ++i) {
    const T sigma = s.stance[i] ? opt_.stance_foot_noise : opt_.swing_foot_noise;
    for (int k = 0; k < 3; ++k) P_(6 + 3 * i + k, 6 + 3 * i + k) += sigma * sigma * dt;
  }
}

// The 7 measurements of one stance foot at once: residual y - H x, gain K = P H' S^-1, Joseph
// update (keeps P symmetric and positive in float).
template <typename T, int N>
void BaseEstimator<T, N>::correct_foot(int i, const EstimatorInput<T, N>& s) {
  const int f = 6 + 3 * i;
  const Eigen::Matrix<T, 3, 3> R = q_.toRotationMatrix();
  const Vec3 r = s.foot_rel.col(i);
  Eigen::Matrix<T, 7, 1> y;
  y.template head<3>() = R * r - (x_.template segment<3>(f) - x_.template head<3>());
  y.template segment<3>(3) = -R * (omega_.cross(r) + s.foot_rel_vel.col(i)) - x_.template segment<3>(3);
  y(6) = opt_.ground_height - x_(f + 2);
  // H: rows 0..2 = -I at p, +I at f_i; rows 3..5 = I at v; row 6 = e_z at f_i.
  Eigen::Matrix<T, 7, kStates> H = Eigen::Matrix<T, 7, kStates>::Zero();
  H.template block<3, 3>(0, 0) = -Eigen::Matrix<T, 3, 3>::Identity();
  H.template block<3, 3>(0, f) = Eigen::Matrix<T, 3, 3>::Identity();
  H.template block<3, 3>(3, 3) = Eigen::Matrix<T, 3, 3>::Identity();
  H(6, f + 2) = T(1);
  Eigen::Matrix<T, 7, 1> rdiag;
  rdiag.template head<3>().setConstant(opt_.kinematic_position_sigma * opt_.kinematic_position_sigma);
  rdiag.template segment<3>(3).setConstant(opt_.kinematic_velocity_sigma * opt_.kinematic_velocity_sigma);
  rdiag(6) = opt_.foot_height_sigma * opt_.foot_height_sigma;
  // Coefficient-based products (lazyProduct) and one vector solve per row: Eigen's blocked
  // matrix-matrix kernels take their workspace from malloc on targets without alloca.
  const Eigen::Matrix<T, kStates, 7> PHt = P_.lazyProduct(H.transpose());
  Eigen::Matrix<T, 7, 7> S = H.lazyProduct(PHt);
  S.diagonal() += rdiag;
  const Eigen::LLT<Eigen::Matrix<T, 7, 7>> llt(S);
  Eigen::Matrix<T, kStates, 7> K;
  for (int row = 0; row < kStates; ++row)
    K.row(row) = llt.solve(Eigen::Matrix<T, 7, 1>(PHt.row(row).transpose())).transpose();
  x_ += K.lazyProduct(y);
  Covariance IKH = Covariance::Identity();
  IKH.noalias() -= K.lazyProduct(H);
  const Covariance IKHP = IKH.lazyProduct(P_);
  Covariance P = IKHP.lazyProduct(IKH.transpose());
  const Eigen::Matrix<T, kStates, 7> KR = K * rdiag.asDiagonal();
  P.noalias() += KR.lazyProduct(K.transpose());
  P_ = T(0.5) * (P + P.transpose());
}

template <typename T, int N>
EstimatorStatus BaseEstimator<T, N>::update(const EstimatorInput<T, N>& s) {
  if (!initialized_) return EstimatorStatus::kNotInitialized;
  if (!finite(s) || !(s.dt > T(0))) return EstimatorStatus::kInvalidInput;
  update_attitude(s);
  const Vec3 v_before = velocity();
  predict(s);
  for (int i = 0; i < N; ++i) {
    if (s.stance[i]) correct_foot(i, s);
  }
  // The base acceleration as the legs see it, for the next attitude step.
  const T alpha = s.dt / (opt_.accel_filter_tau + s.dt);
  accel_world_ += alpha * ((velocity() - v_before) / s.dt - accel_world_);
  const T trace = P_.trace() + x_.sum();
  if (!((trace - trace) == T(0))) {
    initialized_ = false;
    return EstimatorStatus::kDiverged;
  }
  return EstimatorStatus::kOk;
}

template class BaseEstimator<float, 4>;
template class BaseEstimator<double, 4>;

}  // namespace hqpctl::estimation
