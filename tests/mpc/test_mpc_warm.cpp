// Warm start: every step of the quadrotor closed loop (NH = 20) warm-started from the previous
// step's working set and factorization gives the cold answer (the same QP solved from an empty
// working set after a reset) with far fewer active-set steps. The unconstrained shortcut is off
// here so that every step is a QP.
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/mpc/linear_mpc.h"
#include "quadrotor_data.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
using Size = mpc::MpcSize<12, 4, 12, 19>;
}  // namespace

TEST_GROUP(MpcWarmStart){};

TEST(MpcWarmStart, WarmGivesTheColdAnswerInFewerSteps) {
  const test::QuadrotorBenchmark b = test::load_quadrotor(HQPCTL_MPC_DATA, 20);
  CHECK_TRUE(b.ok);
  auto warm = std::make_unique<mpc::LinearMpc<double, Size>>();
  auto cold = std::make_unique<mpc::LinearMpc<double, Size>>();
  for (auto* m : {warm.get(), cold.get()}) {
    CHECK_TRUE(test::load_quadrotor_model(b, *m));
    m->options().unconstrained_shortcut = false;
    LONGS_EQUAL(0, static_cast<int>(m->build()));
  }
  long warm_steps = 0, cold_steps = 0;
  double worst = 0;
  for (int s = 0; s < 100; ++s) {
    double x[12];
    for (int i = 0; i < 12; ++i) x[i] = b.states[static_cast<size_t>(s)][static_cast<size_t>(i)];
    LONGS_EQUAL(0, static_cast<int>(warm->solve(x)));
    cold->qp().reset();  // forget working set and factorization: a cold QP solve
    LONGS_EQUAL(0, static_cast<int>(cold->solve(x)));
    warm_steps += warm->iterations();
    cold_steps += cold->iterations();
    for (int i = 0; i < 4; ++i) worst = std::max(worst, std::fabs(warm->u0()[i] - cold->u0()[i]));
  }
  std::printf("\n  warm %ld active-set steps, cold %ld, max |u0 warm - u0 cold| %.2e\n", warm_steps, cold_steps, worst);
  CHECK_TRUE(worst <= 1e-11);
  CHECK_TRUE(warm_steps * 5 <= cold_steps);
}
