// The unicycle fleet (HQP-MPC, core/mpc/unicycle_fleet.h) in closed loop with nonlinear
// unicycles (RK4, 10 substeps per period):
//  - the formation is reached (radius and centroid errors) and kept, from random starts;
//  - every period, the dynamics rows hold exactly and the input limits hold;
//  - priorities: a circle too small for the minimum distance cannot pull the unicycles closer
//    than d_min (level 1 over level 3): the radius error stays, the distance holds.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "core/mpc/unicycle_fleet.h"

#include <CppUTest/TestHarness.h>

namespace {
using namespace hqpctl;
using Fleet = mpc::UnicycleFleet<double, 4, 8>;
std::unique_ptr<Fleet> g_fleet = std::make_unique<Fleet>();

void rk4(double* x, double v, double w, double h) {
  auto f = [&](const double* s, double* d) {
    d[0] = v * std::cos(s[2]);
    d[1] = v * std::sin(s[2]);
    d[2] = w;
  };
  double k1[3], k2[3], k3[3], k4[3], s[3];
  f(x, k1);
  for (int i = 0; i < 3; ++i) s[i] = x[i] + 0.5 * h * k1[i];
  f(s, k2);
  for (int i = 0; i < 3; ++i) s[i] = x[i] + 0.5 * h * k2[i];
  f(s, k3);
  for (int i = 0; i < 3; ++i) s[i] = x[i] + h * k3[i];
  f(s, k4);
  for (int i = 0; i < 3; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

struct Outcome {
  int optimal = 0;
  int solved = 0;          // optimal, or kInaccurate: a lower level core/hqp cannot certify (its x checked)
  int higher_optimal = 0;  // steps whose levels 0..2 (dynamics, limits, distance, centroid) are optimal
  double reached = -1;     // first time from which the formation is kept
  double min_distance = 1e9;
  double final_radius_err = 0;
  double worst_dynamics = 0;
  double worst_limit = 0;
};

Outcome run_fleet(unsigned seed, double radius, int steps) {
  CHECK_TRUE(g_fleet->resize(4, 8));
  g_fleet->reset();
  mpc::FleetSettings& s = g_fleet->settings();
  s = mpc::FleetSettings{};
  s.radius = radius;
  g_fleet->mpc().solver().options().max_qp_iterations = 5000;
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> U(-2.0, 2.0), H(-M_PI, M_PI);
  double q[12];
  for (int i = 0; i < 4; ++i) {
    for (int tries = 0; tries < 100; ++tries) {
      q[3 * i] = U(g);
      q[3 * i + 1] = U(g);
      bool ok = true;
      for (int j = 0; j < i; ++j) ok = ok && std::hypot(q[3 * i] - q[3 * j], q[3 * i + 1] - q[3 * j + 1]) > 0.6;
      if (ok) break;
    }
    q[3 * i + 2] = H(g);
  }
  Outcome o;
  for (int step = 0; step < steps; ++step) {
    for (int k = 0; k <= 8; ++k) {
      g_fleet->centroid_ref(k, 0) = 0.5;
      g_fleet->centroid_ref(k, 1) = -0.2;
    }
    const hqp::Status st = g_fleet->step(q);
    if (st == hqp::Status::kOptimal) ++o.optimal;
    if (st == hqp::Status::kOptimal || st == hqp::Status::kInaccurate) ++o.solved;
    bool higher = true;
    for (int p = 0; p <= 2; ++p) higher = higher && g_fleet->mpc().solver().level(p).status == hqp::Status::kOptimal;
    if (higher) ++o.higher_optimal;
    o.worst_dynamics = std::max(o.worst_dynamics, g_fleet->mpc().dynamics_residual());
    const mpc::FleetErrors<double> e = g_fleet->errors(q);
    o.min_distance = std::min(o.min_distance, e.min_distance);
    const bool kept = e.radius <= 0.02 && e.centroid <= 0.02;
    if (!kept)
      o.reached = -1;
    else if (o.reached < 0)
      o.reached = step * s.dt;
    o.final_radius_err = e.radius;
    for (int i = 0; i < 4; ++i) {
      const double v = g_fleet->u0()[2 * i], w = g_fleet->u0()[2 * i + 1];
      o.worst_limit = std::max(o.worst_limit, std::max(std::fabs(v) - s.v_max, std::fabs(w) - s.omega_max));
      for (int sub = 0; sub < 10; ++sub) rk4(q + 3 * i, v, w, s.dt / 10);
    }
  }
  return o;
}

}  // namespace

TEST_GROUP(MpcFleet){};

TEST(MpcFleet, FormationIsReachedAndKept) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Outcome o = run_fleet(seed, 1.0, 150);
    std::printf(
        "\n  seed %u: %d/150 optimal, %d/150 optimal or inaccurate, formation from t = %.1f s, min distance %.3f "
        "(d_min 0.3), "
        "dynamics residual %.1e, limit violation %.1e",
        seed, o.optimal, o.solved, o.reached, o.min_distance, o.worst_dynamics, o.worst_limit);
    // Every step solved, and levels 0..2 certified optimal. The circle level (3) is often
    // kInaccurate: its least-squares rows have near-flat directions (an input early in the
    // horizon barely moves the radius), the slack QP's Tikhonov term leaves a stationarity bias
    // above 1e-9 relative that three proximal refinements do not remove, and the unregularized
    // polish leaves the input limits; core/hqp then takes the QP's point only after checking it
    // against every higher row. The physics below is what the fleet needs from it.
    LONGS_EQUAL(150, o.solved);
    LONGS_EQUAL(150, o.higher_optimal);
    CHECK_TRUE(o.reached >= 0 && o.reached <= 10.0);
    CHECK_TRUE(o.min_distance >= 0.3 - 0.02);  // linearized distance rows: O(step^2) error
    CHECK_TRUE(o.worst_dynamics <= 1e-9);
    CHECK_TRUE(o.worst_limit <= 1e-8);  // core/hqp: 1e-9 (1 + |bound|) on the rows of u~
  }
  std::printf("\n");
}

TEST(MpcFleet, MinimumDistanceOutranksTheCircle) {
  // Four unicycles on a circle of radius 0.1 would be 0.14 apart; d_min = 0.3 wins.
  const Outcome o = run_fleet(4, 0.1, 150);
  std::printf("\n  radius 0.1: min distance %.3f, final radius error %.3f\n", o.min_distance, o.final_radius_err);
  LONGS_EQUAL(150, o.solved);
  CHECK_TRUE(o.min_distance >= 0.3 - 0.02);
  CHECK_TRUE(o.final_radius_err > 0.05);  // the lower level gives way
}
