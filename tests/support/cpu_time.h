#pragma once
// Thread CPU time for timing assertions: immune to other processes on a noisy 2-core machine
// (it still counts cache effects and frequency changes, hence budgets with stated margins).
#include <time.h>

#include <cstdint>

namespace hqpctl::test {

inline std::int64_t thread_cpu_time_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace hqpctl::test
