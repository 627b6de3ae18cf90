#pragma once
// A campaign: many generated cases per family, solved by core/qp, judged by the oracle,
// tallied; failing cases optionally dumped (dump.h). Shared by the CI test and qp_campaign.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "case.h"
#include "judge.h"

namespace hqpctl::qp_adv {

struct CampaignOptions {
  std::uint64_t seed = 1;
  long cases_per_family = 1000;  ///< family 9: solves (kWarmSteps per sequence)
  long first_index = 0;          ///< index of the first case of every family
  std::vector<Family> families;  ///< empty: all nine
  int threads = 1;
  std::string dump_dir;         ///< empty: no dumps
  int max_dumps_per_kind = 10;  ///< per (family, verdict), besides the smallest
  bool dump_inaccurate = true;
};

struct SmallestFailure {
  long index = -1;
  int n = 0, m = 0;
  std::string variant, detail, path;
};

struct CampaignResult {
  Tally tally;
  /// Smallest (n + m, then index) failing case per (family, verdict).
  std::map<std::pair<int, int>, SmallestFailure> smallest;
  double seconds = 0;
};

CampaignResult run_campaign(const CampaignOptions& opt);

/// "wrong-optimal: 3 (smallest: DIR/...json, n 5, m 7, variant ...)" lines.
std::string smallest_report(const CampaignResult& r);

}  // namespace hqpctl::qp_adv
