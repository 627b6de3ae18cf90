// Dispatch from (family, campaign seed, index) to the family generators; names.
#include "generator.h"

#include <cstdlib>

namespace hqpctl::qp_adv {

const char* family_name(Family f) {
  switch (f) {
    case Family::kIllConditioned:
      return "ill_conditioned";
    case Family::kLpSemidefinite:
      return "lp_semidefinite";
    case Family::kInfeasible:
      return "infeasible";
    case Family::kScaling:
      return "scaling";
    case Family::kUnbounded:
      return "unbounded";
    case Family::kNonconvex:
      return "nonconvex";
    case Family::kDegenerateLp:
      return "degenerate_lp";
    case Family::kInvalidInput:
      return "invalid_input";
    case Family::kWarmStart:
      return "warm_start";
  }
  return "?";
}

bool family_from_string(const std::string& s, Family* out) {
  for (int f = 1; f <= kFamilyCount; ++f) {
    const Family fam = static_cast<Family>(f);
    if (s == family_name(fam) || s == std::to_string(f)) {
      *out = fam;
      return true;
    }
  }
  return false;
}

const char* truth_name(Truth t) {
  switch (t) {
    case Truth::kOptimal:
      return "optimal";
    case Truth::kInfeasible:
      return "infeasible";
    case Truth::kUnbounded:
      return "unbounded";
    case Truth::kNonconvex:
      return "nonconvex";
    case Truth::kInvalidInput:
      return "invalid_input";
    case Truth::kUnknown:
      return "unknown";
  }
  return "?";
}

Case generate_case(Family f, std::uint64_t campaign_seed, long index) {
  Case c;
  c.family = f;
  c.index = index;
  c.seed = case_seed(campaign_seed, static_cast<int>(f), static_cast<std::uint64_t>(index));
  Rng rng(c.seed);
  switch (f) {
    case Family::kIllConditioned:
      gen_ill_conditioned(c, rng);
      break;
    case Family::kLpSemidefinite:
      gen_lp_semidefinite(c, rng);
      break;
    case Family::kInfeasible:
      gen_infeasible(c, rng);
      break;
    case Family::kScaling:
      gen_scaling(c, rng);
      break;
    case Family::kUnbounded:
      gen_unbounded(c, rng);
      break;
    case Family::kNonconvex:
      gen_nonconvex(c, rng);
      break;
    case Family::kDegenerateLp:
      gen_degenerate_lp(c, rng);
      break;
    case Family::kInvalidInput:
      gen_invalid(c, rng);
      break;
    case Family::kWarmStart: {
      std::vector<Case> seq = generate_sequence(campaign_seed, index / kWarmSteps);
      return seq[static_cast<size_t>(index % kWarmSteps)];
    }
  }
  c.family = f;
  c.index = index;
  if (c.n > 64 || c.m > 160) c.large = !c.view.over_capacity;
  return c;
}

std::vector<Case> generate_sequence(std::uint64_t campaign_seed, long sequence) {
  const std::uint64_t seed =
      case_seed(campaign_seed, static_cast<int>(Family::kWarmStart), static_cast<std::uint64_t>(sequence));
  Rng rng(seed);
  std::vector<Case> seq = gen_warm_sequence(seed, rng);
  for (size_t t = 0; t < seq.size(); ++t) seq[t].index = sequence * kWarmSteps + static_cast<long>(t);
  return seq;
}

}  // namespace hqpctl::qp_adv
