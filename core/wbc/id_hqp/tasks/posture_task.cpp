// Joint posture: qdd_j = kp (q_ref,j - q_j) - kd qd_j for every actuated joint j (gains
// kp_lin(0), kd_lin(0) of the task, the same for every joint).
#include "core/wbc/id_hqp/tasks/tasks.h"

namespace hqpctl::wbc::id_hqp {

template <class T>
IdHqpStatus write_posture_task(const TaskContext<T>& ctx, const Task<T>& task, const TaskReference<T>& ref, T sqrt_w,
                               T* A, int lda, T* b) {
  (void)ref;
  const T kp = task.kp_lin(0);
  const T kd = task.kd_lin(0);
  for (int j = 0; j < ctx.n; ++j) {
    const int iv = ctx.joint_iv[j];
    const int iq = ctx.joint_iq[j];
    A[j * lda + iv] = sqrt_w;
    b[j] = sqrt_w * (kp * (ctx.in->posture_ref[j] - ctx.in->q[iq]) - kd * ctx.in->v[iv]);
  }
  return IdHqpStatus::kOk;
}

template IdHqpStatus write_posture_task<float>(const TaskContext<float>&, const Task<float>&,
                                               const TaskReference<float>&, float, float*, int, float*);
template IdHqpStatus write_posture_task<double>(const TaskContext<double>&, const Task<double>&,
                                                const TaskReference<double>&, double, double*, int, double*);

}  // namespace hqpctl::wbc::id_hqp
