// Centre of mass (world axes): Jcom u_dot = a_ref + Kd (v_ref - Jcom v) + Kp (c_ref - c) - Jdot_com v,
// with Jdot_com v = (centroidal bias, linear part) / mass (core/model/centroidal.h).
#include "core/model/centroidal.h"
#include "core/wbc/id_hqp/tasks/tasks.h"

namespace hqpctl::wbc::id_hqp {

template <class T>
IdHqpStatus write_com_task(const TaskContext<T>& ctx, const Task<T>& task, const TaskReference<T>& ref, T sqrt_w, T* A,
                           int lda, T* b) {
  const int nv = ctx.nv;
  model::Vec6<T> hdot;
  if (model::centroidal_bias<T>(ctx.m, ctx.d, &hdot) != model::Status::kOk || !(ctx.m.mass > T(0)))
    return IdHqpStatus::kModelFailed;
  const T* Jc = ctx.d.Jcom;  // 3 x nv column-major
  for (int i = 0; i < 3; ++i) {
    T jv = T(0);
    for (int c = 0; c < nv; ++c) jv += Jc[i + 3 * c] * ctx.in->v[c];
    const T a = ref.acceleration(i) + task.kd_lin(i) * (ref.velocity(i) - jv) +
                task.kp_lin(i) * (ref.position(i) - ctx.d.com[i]) - hdot(i) / ctx.m.mass;
    for (int c = 0; c < nv; ++c) A[i * lda + c] = sqrt_w * Jc[i + 3 * c];
    b[i] = sqrt_w * a;
  }
  return IdHqpStatus::kOk;
}

template IdHqpStatus write_com_task<float>(const TaskContext<float>&, const Task<float>&, const TaskReference<float>&,
                                           float, float*, int, float*);
template IdHqpStatus write_com_task<double>(const TaskContext<double>&, const Task<double>&,
                                            const TaskReference<double>&, double, double*, int, double*);

}  // namespace hqpctl::wbc::id_hqp
