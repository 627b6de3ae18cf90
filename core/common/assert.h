#pragma once
// HQPCTL_ASSERT(cond): checks a programmer error — an index or capacity precondition the caller
// broke — never a run-time condition (bad data, a failing solve, a bus fault: those are status
// values). Active when HQPCTL_ASSERT_ENABLED is 1: Debug builds (the host-debug preset) and any
// build configured with -DHQPCTL_ASSERTS=ON; otherwise it compiles to nothing and `cond` is not
// evaluated, so it may not have side effects.
//
// A failed check calls the handler the application installed (ETL style: a function pointer,
// no heap, no exceptions):
//   hqpctl::set_assert_handler(&my_handler);   // void my_handler(const char* file, int line,
//                                              //                 const char* expression)
// A handler may report and stop (firmware: a fault exit), or leave by longjmp (a test that
// proves a check fires); if it returns, the checked function carries on as in a release build.
// Without a handler: on Linux "file:line: HQPCTL_ASSERT(cond) failed" on stderr and abort();
// elsewhere (bare-metal targets, no stdio) a trap instruction.
//
// This header is project infrastructure, not math: core/common (this and joint_setpoint.h) is
// the part of core/ that hal/ includes.
#ifndef HQPCTL_ASSERT_ENABLED
#define HQPCTL_ASSERT_ENABLED 0
#endif

#if defined(__linux__)
#include <cstdio>
#include <cstdlib>
#endif

namespace hqpctl {

using AssertHandler = void (*)(const char* file, int line, const char* expression);

namespace detail {
inline AssertHandler g_assert_handler = nullptr;
}  // namespace detail

/// Installs the handler of failed checks (nullptr: the default). Not thread-safe: set it once
/// at start-up, before any checked call.
inline void set_assert_handler(AssertHandler handler) { detail::g_assert_handler = handler; }
inline AssertHandler assert_handler() { return detail::g_assert_handler; }

/// Called by HQPCTL_ASSERT on failure.
[[gnu::cold, gnu::noinline]] inline void assert_failed(const char* file, int line, const char* expression) {
  if (detail::g_assert_handler != nullptr) {
    detail::g_assert_handler(file, line, expression);
    return;
  }
#if defined(__linux__)
  std::fprintf(stderr, "%s:%d: HQPCTL_ASSERT(%s) failed\n", file, line, expression);
  std::abort();
#else
  __builtin_trap();
#endif
}

}  // namespace hqpctl

#if HQPCTL_ASSERT_ENABLED
#define HQPCTL_ASSERT(cond) ((cond) ? static_cast<void>(0) : ::hqpctl::assert_failed(__FILE__, __LINE__, #cond))
#else
#define HQPCTL_ASSERT(cond) static_cast<void>(0)
#endif
