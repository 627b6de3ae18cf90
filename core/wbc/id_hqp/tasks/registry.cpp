// The task registry: kind -> writer (one line per task kind).
#include "core/wbc/id_hqp/tasks/tasks.h"

namespace hqpctl::wbc::id_hqp {

template <class T>
TaskWriter<T> task_writer(TaskKind kind) {
  switch (kind) {
    case TaskKind::kFramePosition:
    case TaskKind::kFrameOrientation:
    case TaskKind::kFramePose:
      return &write_frame_task<T>;
    case TaskKind::kCom:
      return &write_com_task<T>;
    case TaskKind::kPosture:
      return &write_posture_task<T>;
    case TaskKind::kRegularization:
      return &write_regularization_task<T>;
  }
  return nullptr;
}

template TaskWriter<float> task_writer<float>(TaskKind);
template TaskWriter<double> task_writer<double>(TaskKind);

}  // namespace hqpctl::wbc::id_hqp
