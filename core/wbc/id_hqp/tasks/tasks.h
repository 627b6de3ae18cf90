#pragma once
// The task library of the inverse-dynamics HQP: one writer per task kind, each in its own file,
// registered in registry.cpp (adding a task: a TaskKind value, its task_rows entry, one file
// with its writer, one line in registry.cpp). Every writer fills task_rows(kind) zeroed rows of
//   sqrt(w) (a x - b) = 0,   x = [u_dot; F],
// the PD law of README.md "Tasks": a desired acceleration a_des = a_ref + Kd (v_ref - J v) +
// Kp e, and J u_dot = a_des - Jdot v (because d/dt (J v) = J u_dot + Jdot v).
#include "core/wbc/id_hqp/id_hqp_core.h"

namespace hqpctl::wbc::id_hqp {

template <class T>
IdHqpStatus write_frame_task(const TaskContext<T>& ctx, const Task<T>& task, const TaskReference<T>& ref, T sqrt_w,
                             T* A, int lda, T* b);
template <class T>
IdHqpStatus write_com_task(const TaskContext<T>& ctx, const Task<T>& task, const TaskReference<T>& ref, T sqrt_w, T* A,
                           int lda, T* b);
template <class T>
IdHqpStatus write_posture_task(const TaskContext<T>& ctx, const Task<T>& task, const TaskReference<T>& ref, T sqrt_w,
                               T* A, int lda, T* b);
template <class T>
IdHqpStatus write_regularization_task(const TaskContext<T>& ctx, const Task<T>& task, const TaskReference<T>& ref,
                                      T sqrt_w, T* A, int lda, T* b);

}  // namespace hqpctl::wbc::id_hqp
