#pragma once
// The humanoid MJCF (host_sim/models/humanoid.xml, HQPCTL_HUMANOID_XML) compiled by MuJoCo 2.2.2
// for the humanoid tests, and the switch that shortens their closed loops in sanitizer builds.
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>

namespace hqpctl::wbc::test {

// Unoptimized or sanitizer builds (host-debug: -O1, ASan + UBSan) run several times slower: the
// closed-loop tests run a short prefix of each scenario there, for the memory and UB checks, and
// assert the balance criteria (tilt, CoM) on the full length in optimized builds only.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
inline constexpr bool kFullLength = true;
#else
inline constexpr bool kFullLength = false;
#endif

// A MuJoCo error leaves the test nothing to check: report it and stop.
inline void abort_on_mujoco_error(const char* msg) {
  std::fprintf(stderr, "MuJoCo error: %s\n", msg);
  std::abort();
}

/// The compiled humanoid; nullptr (with the compiler's message on stderr) if it does not load.
/// Call it from a static initializer: MuJoCo's compiler keeps some heap, which CppUTest's leak
/// detector would otherwise blame on the first test.
inline mjModel* load_humanoid_model() {
  mju_user_error = abort_on_mujoco_error;
  char err[1000] = "";
  mjModel* m = mj_loadXML(HQPCTL_HUMANOID_XML, nullptr, err, sizeof(err));
  if (m == nullptr) std::fprintf(stderr, "mj_loadXML: %s\n", err);
  return m;
}

}  // namespace hqpctl::wbc::test
