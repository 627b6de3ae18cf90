// Thread CPU time for hqp_solve's *_time_us fields (declared in hqp_file.h).
#include <time.h>

#include "hqp_file.h"

namespace hqpctl::tools {

double thread_cpu_time_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

}  // namespace hqpctl::tools
