// Campaign loop (see campaign.h): work units (one case, or one warm-start sequence) handed to
// worker threads through an atomic counter; each worker owns its solvers and its tally.
#include "campaign.h"

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "dump.h"
#include "generator.h"

namespace hqpctl::qp_adv {
namespace {

struct Unit {
  Family family;
  long index;  ///< case index, or sequence index for family 9
};

struct Shared {
  const CampaignOptions& opt;
  std::vector<Unit> units;
  std::atomic<size_t> next{0};
  std::mutex mu;
  std::map<std::pair<int, int>, int> dumped;
  CampaignResult result;
};

bool failing(Verdict v, bool inaccurate) { return v != Verdict::kAgree && (inaccurate || v != Verdict::kInaccurate); }

std::string base_name(const Case& c, Verdict v) {
  return std::string(family_name(c.family)) + "_" + verdict_name(v) + "_" + std::to_string(c.index);
}

/// Dumps (first few per kind) and keeps the smallest per (family, verdict), under the lock.
void record_failure(Shared& sh, const Case& c, const Outcome& o, const std::vector<Case>* seq) {
  if (!failing(o.verdict, sh.opt.dump_inaccurate)) return;
  const std::pair<int, int> key{static_cast<int>(c.family), static_cast<int>(o.verdict)};
  std::lock_guard<std::mutex> lock(sh.mu);
  SmallestFailure& s = sh.result.smallest[key];
  const bool smaller = s.index < 0 || c.n + c.m < s.n + s.m || (c.n + c.m == s.n + s.m && c.index < s.index);
  int& count = sh.dumped[key];
  const bool dump = !sh.opt.dump_dir.empty() && (count < sh.opt.max_dumps_per_kind || smaller);
  std::string path;
  if (dump) {
    path = sh.opt.dump_dir + "/" + base_name(c, o.verdict) + ".json";
    write_text(path, case_json(c, o, sh.opt.seed) + "\n");
    if (seq) {
      std::string lines;
      for (const Case& st : *seq) {
        lines += case_json(st, Outcome{}, sh.opt.seed) + "\n";
        if (st.step == c.step) break;
      }
      write_text(sh.opt.dump_dir + "/" + base_name(c, o.verdict) + ".jsonl", lines);
    }
    ++count;
  }
  if (smaller) {
    s.index = c.index;
    s.n = c.n;
    s.m = c.m;
    s.variant = c.variant;
    s.detail = o.detail;
    s.path = path;
  }
}

void worker(Shared& sh) {
  Runner runner;
  Tally tally;
  for (;;) {
    const size_t k = sh.next.fetch_add(1);
    if (k >= sh.units.size()) break;
    const Unit u = sh.units[k];
    if (u.family == Family::kWarmStart) {
      const std::vector<Case> seq = generate_sequence(sh.opt.seed, u.index);
      const std::vector<Outcome> out = runner.run_sequence(seq);
      for (size_t t = 0; t < seq.size(); ++t) {
        tally.add(seq[t], out[t]);
        record_failure(sh, seq[t], out[t], &seq);
      }
      continue;
    }
    const Case c = generate_case(u.family, sh.opt.seed, u.index);
    const Outcome o = runner.run(c);
    tally.add(c, o);
    record_failure(sh, c, o, nullptr);
  }
  std::lock_guard<std::mutex> lock(sh.mu);
  sh.result.tally.merge(tally);
}

}  // namespace

CampaignResult run_campaign(const CampaignOptions& opt) {
  Shared sh{opt, {}, {}, {}, {}, {}};
  std::vector<Family> fams = opt.families;
  if (fams.empty()) {
    for (int f = 1; f <= kFamilyCount; ++f) fams.push_back(static_cast<Family>(f));
  }
  for (Family f : fams) {
    if (f == Family::kWarmStart) {
      const long first = opt.first_index / kWarmSteps;
      const long seqs = (opt.cases_per_family + kWarmSteps - 1) / kWarmSteps;
      for (long s = 0; s < seqs; ++s) sh.units.push_back({f, first + s});
    } else {
      for (long i = 0; i < opt.cases_per_family; ++i) sh.units.push_back({f, opt.first_index + i});
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = opt.threads < 1 ? 1 : opt.threads;
  if (threads == 1) {
    worker(sh);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back([&sh] { worker(sh); });
    for (auto& th : pool) th.join();
  }
  sh.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sh.result;
}

std::string smallest_report(const CampaignResult& r) {
  std::string s;
  for (const auto& [key, f] : r.smallest) {
    const long count = r.tally.family.count(key.first) ? r.tally.family.at(key.first)[key.second] : 0;
    s += std::string(family_name(static_cast<Family>(key.first))) + " " +
         verdict_name(static_cast<Verdict>(key.second)) + ": " + std::to_string(count) + " (smallest: index " +
         std::to_string(f.index) + ", n " + std::to_string(f.n) + ", m " + std::to_string(f.m) + ", " + f.variant +
         (f.path.empty() ? "" : ", " + f.path) + ")\n    " + f.detail + "\n";
  }
  return s;
}

}  // namespace hqpctl::qp_adv
