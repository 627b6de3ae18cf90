// The adversarial campaign (hqp_campaign.h) as a CI test: 10,000 cases from seed 1, every
// property must hold in every case. Long runs: build/host/bin/hqp_campaign --cases 1000000.
#include <cstdio>

#include "alloc_counter.h"
#include "hqp_campaign.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl::test;

namespace {
// Unoptimized / sanitizer builds (host-debug) run a tenth of the cases: same families.
#if defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
constexpr long kCases = 10000;
#else
constexpr long kCases = 1000;
#endif
}  // namespace

TEST_GROUP(HqpAdversarial){};

TEST(HqpAdversarial, TenThousandCasesEveryPropertyHolds) {
  CHECK_TRUE(heap_counting_active());
  CampaignOptions opt;
  opt.seed = 1;
  opt.cases = kCases;
  const CampaignStats s = run_campaign(opt);
  std::printf("\n");
  print_campaign(s, stdout);
  LONGS_EQUAL(kCases, s.cases);
  for (int k = 0; k < kNumProperties; ++k) LONGS_EQUAL(0, s.failures[k]);
  // outside the documented domain (scaled, near-dependent stacks) only the accuracy properties
  // may fail (counted and printed); the others hold everywhere
  for (Property p : {Property::kNan, Property::kHeap, Property::kInvalid, Property::kStatus, Property::kReport})
    LONGS_EQUAL(0, s.failures_outside[static_cast<int>(p)]);
  // the families really reach what they are meant to reach
  CHECK(s.invalid_cases > kCases / 100);
  CHECK(s.capped_cases > kCases / 10);
  CHECK(s.not_optimal_cases > kCases / 50);
  CHECK(s.quadruped_cases > kCases / 100);
  CHECK(s.brute_force_cases > kCases / 50);
  CHECK(s.level0_hard_checked > kCases / 5);
}
