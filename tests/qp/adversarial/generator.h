#pragma once
// The adversarial generator: one case (or, for family 9, one warm-start sequence) per seed.
// Deterministic: generate_case(f, seed, i) is the same on every run and machine, so a failing
// case is identified by (family, campaign seed, index) alone.
#include <cstdint>
#include <vector>

#include "case.h"
#include "rng.h"

namespace hqpctl::qp_adv {

/// Steps per warm-start sequence (family 9): case index i is step i % kWarmSteps of
/// sequence i / kWarmSteps.
inline constexpr int kWarmSteps = 16;

Case generate_case(Family f, std::uint64_t campaign_seed, long index);
std::vector<Case> generate_sequence(std::uint64_t campaign_seed, long sequence);

// Per-family generators (gen_*.cpp): fill c from rng (c.family, c.seed, c.index are set).
void gen_ill_conditioned(Case& c, Rng& rng);
void gen_lp_semidefinite(Case& c, Rng& rng);
void gen_infeasible(Case& c, Rng& rng);
void gen_scaling(Case& c, Rng& rng);
void gen_unbounded(Case& c, Rng& rng);
void gen_nonconvex(Case& c, Rng& rng);
void gen_degenerate_lp(Case& c, Rng& rng);
void gen_invalid(Case& c, Rng& rng);
std::vector<Case> gen_warm_sequence(std::uint64_t seed, Rng& rng);

}  // namespace hqpctl::qp_adv
