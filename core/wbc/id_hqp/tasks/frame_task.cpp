// Frame position / orientation / pose (world axes, the frame's world-aligned Jacobian):
//   J_p u_dot = a_ref + Kd_lin (v_ref - J_p v) + Kp_lin (p_ref - p) - (Jdot v)_lin
//   J_w u_dot = alpha_ref + Kd_ang (w_ref - J_w v) + Kp_ang log(R_ref R^T) - (Jdot v)_ang
// log(R_ref R^T) is the rotation vector (world axes) that takes R to R_ref (core/wbc/so3.h).
#include <Eigen/Geometry>

#include "core/model/kinematics.h"
#include "core/wbc/id_hqp/tasks/tasks.h"
#include "core/wbc/so3.h"

namespace hqpctl::wbc::id_hqp {

template <class T>
IdHqpStatus write_frame_task(const TaskContext<T>& ctx, const Task<T>& task, const TaskReference<T>& ref, T sqrt_w,
                             T* A, int lda, T* b) {
  if (task.frame < 0 || task.frame >= ctx.m.nf) return IdHqpStatus::kInvalidInput;
  const int nv = ctx.nv;
  const model::MatRef<T> J{ctx.J6, 6, nv, 6};
  model::Transform<T> X;
  model::Motion<T> bias;
  if (model::frame_jacobian<T>(ctx.m, ctx.d, task.frame, model::Ref::kWorldAligned, J) != model::Status::kOk ||
      model::frame_placement<T>(ctx.m, ctx.d, task.frame, &X) != model::Status::kOk ||
      model::frame_bias_acceleration<T>(ctx.m, ctx.d, task.frame, model::Ref::kWorldAligned, &bias) !=
          model::Status::kOk)
    return IdHqpStatus::kModelFailed;
  Eigen::Matrix<T, 6, 1> Jv = Eigen::Matrix<T, 6, 1>::Zero();
  for (int c = 0; c < nv; ++c)
    for (int r = 0; r < 6; ++r) Jv(r) += J(r, c) * ctx.in->v[c];
  const bool lin = task.kind != TaskKind::kFrameOrientation;
  const bool ang = task.kind != TaskKind::kFramePosition;
  int row = 0;
  if (lin) {
    const Eigen::Matrix<T, 3, 1> a = ref.acceleration + task.kd_lin.cwiseProduct(ref.velocity - Jv.template head<3>()) +
                                     task.kp_lin.cwiseProduct(ref.position - X.p) - bias.lin;
    for (int i = 0; i < 3; ++i, ++row) {
      for (int c = 0; c < nv; ++c) A[row * lda + c] = sqrt_w * J(i, c);
      b[row] = sqrt_w * a(i);
    }
  }
  if (ang) {
    const Eigen::Quaternion<T> qc(X.R);
    const Eigen::Matrix<T, 3, 1> e = quaternion_log<T>(ref.orientation.normalized() * qc.conjugate());
    const Eigen::Matrix<T, 3, 1> a = ref.angular_acceleration +
                                     task.kd_ang.cwiseProduct(ref.angular_velocity - Jv.template tail<3>()) +
                                     task.kp_ang.cwiseProduct(e) - bias.ang;
    for (int i = 0; i < 3; ++i, ++row) {
      for (int c = 0; c < nv; ++c) A[row * lda + c] = sqrt_w * J(3 + i, c);
      b[row] = sqrt_w * a(i);
    }
  }
  return IdHqpStatus::kOk;
}

template IdHqpStatus write_frame_task<float>(const TaskContext<float>&, const Task<float>&, const TaskReference<float>&,
                                             float, float*, int, float*);
template IdHqpStatus write_frame_task<double>(const TaskContext<double>&, const Task<double>&,
                                              const TaskReference<double>&, double, double*, int, double*);

}  // namespace hqpctl::wbc::id_hqp
