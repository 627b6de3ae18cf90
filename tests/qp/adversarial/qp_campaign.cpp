// qp_campaign: long runs of the adversarial QP campaign against core/qp (README.md).
//
//   qp_campaign [--cases N] [--seed S] [--family F] [--threads T] [--dump-dir DIR]
//               [--first I] [--max-dumps K] [--by-variant] [--case I]
//
// --cases N     cases per family with --family, else N in total split over the nine families
// --family F    1..9 or a name (ill_conditioned, lp_semidefinite, infeasible, scaling,
//               unbounded, nonconvex, degenerate_lp, invalid_input, warm_start); repeatable
// --dump-dir    failing cases as hqp_solve JSON (+ .jsonl sequences for warm starts)
// --case I      run case I of the (single) --family only and print its JSON and verdict
// Exit code: 0 when the targets hold (0 wrong-optimal, 0 false-infeasible, 0 crash,
// 0 over-iteration-bound, >= 99.9% agree), 1 otherwise, 2 on bad arguments.
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "campaign.h"
#include "dump.h"
#include "generator.h"

namespace {

using namespace hqpctl::qp_adv;

void usage() {
  std::fprintf(stderr,
               "usage: qp_campaign [--cases N] [--seed S] [--family F]... [--threads T] [--dump-dir DIR]\n"
               "                   [--first I] [--max-dumps K] [--by-variant] [--case I]\n");
}

bool parse_long(const char* s, long* out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (!end || *end != '\0' || v < 0) return false;
  *out = v;
  return true;
}

int run_one(const CampaignOptions& opt, long index) {
  if (opt.families.size() != 1) {
    std::fprintf(stderr, "qp_campaign: --case needs exactly one --family\n");
    return 2;
  }
  const Family f = opt.families[0];
  Runner runner;
  Outcome o;
  Case c;
  if (f == Family::kWarmStart) {
    const std::vector<Case> seq = generate_sequence(opt.seed, index / kWarmSteps);
    const std::vector<Outcome> out = runner.run_sequence(seq);
    c = seq[static_cast<size_t>(index % kWarmSteps)];
    o = out[static_cast<size_t>(index % kWarmSteps)];
  } else {
    c = generate_case(f, opt.seed, index);
    o = runner.run(c);
  }
  std::printf("%s\n", case_json(c, o, opt.seed).c_str());
  std::fprintf(stderr, "%s/%s index %ld n %d m %d: %s (%s) %s\n", family_name(f), c.variant.c_str(), index, c.n, c.m,
               verdict_name(o.verdict), o.status_name, o.detail.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CampaignOptions opt;
  long cases = 100000;
  long one = -1;
  bool by_variant = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    long v = 0;
    if (a == "--cases" && has && parse_long(argv[i + 1], &v)) {
      cases = v;
    } else if (a == "--seed" && has && parse_long(argv[i + 1], &v)) {
      opt.seed = static_cast<std::uint64_t>(v);
    } else if (a == "--threads" && has && parse_long(argv[i + 1], &v) && v >= 1) {
      opt.threads = static_cast<int>(v);
    } else if (a == "--first" && has && parse_long(argv[i + 1], &v)) {
      opt.first_index = v;
    } else if (a == "--max-dumps" && has && parse_long(argv[i + 1], &v)) {
      opt.max_dumps_per_kind = static_cast<int>(v);
    } else if (a == "--case" && has && parse_long(argv[i + 1], &v)) {
      one = v;
    } else if (a == "--dump-dir" && has) {
      opt.dump_dir = argv[i + 1];
    } else if (a == "--family" && has) {
      Family f;
      if (!family_from_string(argv[i + 1], &f)) {
        std::fprintf(stderr, "qp_campaign: unknown family %s\n", argv[i + 1]);
        return 2;
      }
      opt.families.push_back(f);
    } else if (a == "--by-variant") {
      by_variant = true;
      continue;
    } else {
      usage();
      return a == "--help" || a == "-h" ? 0 : 2;
    }
    ++i;
  }
  if (one >= 0) return run_one(opt, one);
  const long nfam = opt.families.empty() ? kFamilyCount : static_cast<long>(opt.families.size());
  opt.cases_per_family = opt.families.empty() ? (cases + nfam - 1) / nfam : cases;
  if (!opt.dump_dir.empty()) ::mkdir(opt.dump_dir.c_str(), 0755);
  const CampaignResult r = run_campaign(opt);
  std::printf("qp_campaign --seed %llu: %ld cases, %d thread(s), %.1f s\n\n%s\n%s",
              static_cast<unsigned long long>(opt.seed), r.tally.cases(), opt.threads, r.seconds,
              r.tally.table(by_variant).c_str(), smallest_report(r).c_str());
  const bool targets =
      r.tally.total(Verdict::kWrongOptimal) == 0 && r.tally.total(Verdict::kFalseInfeasible) == 0 &&
      r.tally.total(Verdict::kCrashOrNaN) == 0 && r.tally.total(Verdict::kOverIterationBound) == 0 &&
      static_cast<double>(r.tally.total(Verdict::kAgree)) >= 0.999 * static_cast<double>(r.tally.cases());
  return targets ? 0 : 1;
}
