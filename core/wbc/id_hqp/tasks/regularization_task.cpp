// Regularization: u_dot = 0 and s_f sqrt(Q_i) (F_i - a F_def,i) = 0 for every force component
// (Q, F_def: the contact's Table II weight and default wrench, a its activation, s_f
// options.force_scale). On the last level it picks one point of what the levels above leave
// free: the internal contact forces closest to F_def in the paper's Q metric, no null-space
// drift of u_dot.
#include <cmath>

#include "core/wbc/id_hqp/tasks/tasks.h"

namespace hqpctl::wbc::id_hqp {

template <class T>
IdHqpStatus write_regularization_task(const TaskContext<T>& ctx, const Task<T>& task, const TaskReference<T>& ref,
                                      T sqrt_w, T* A, int lda, T* b) {
  (void)task;
  (void)ref;
  for (int i = 0; i < ctx.nv; ++i) {
    A[i * lda + i] = sqrt_w;
    b[i] = T(0);
  }
  const CoreInput<T>& in = *ctx.in;
  const T sf = in.options->force_scale;
  for (int k = 0; k < in.num_contacts; ++k) {
    const int c0 = ctx.contact_col[k];
    if (c0 < 0) continue;
    const ContactSpec<T>& s = in.contacts[k].spec;
    const int dim = contact_dim(s.kind);
    for (int i = 0; i < dim; ++i) {
      const int r = ctx.nv + c0 + i;
      const T w = sqrt_w * sf * std::sqrt(s.weight[i]);
      A[r * lda + r] = w * ctx.force_unit;  // the variable is F / force_unit
      b[r] = w * in.activation[k] * s.f_def[i];
    }
  }
  return IdHqpStatus::kOk;
}

template IdHqpStatus write_regularization_task<float>(const TaskContext<float>&, const Task<float>&,
                                                      const TaskReference<float>&, float, float*, int, float*);
template IdHqpStatus write_regularization_task<double>(const TaskContext<double>&, const Task<double>&,
                                                       const TaskReference<double>&, double, double*, int, double*);

}  // namespace hqpctl::wbc::id_hqp
