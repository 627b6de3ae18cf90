// hqp_campaign: the adversarial campaign of core/hqp (hqp_campaign.h) as a program, for long
// runs. Usage: hqp_campaign [--cases N] [--seed S] [--brute-every K] [--print N] [--progress]
//                      [--faults SHARE] [--findings DIR]
//        hqp_campaign --explain SEED     (one case: stack, per-level results, certificates)
//        hqp_campaign --write SEED FILE  (the case's stack as an hqp_solve HQP file)
// Exit code 0 when no case failed, 1 otherwise, 2 on a bad command line.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "adversarial_hqp.h"
#include "hqp_campaign.h"

int main(int argc, char** argv) {
  hqpctl::test::CampaignOptions opt;
  opt.cases = 1000000;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (!std::strcmp(argv[i], "--cases") && more) opt.cases = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && more) opt.seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--brute-every") && more) opt.brute_force_every = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--print") && more) opt.print_failures = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--progress")) opt.progress = true;
    else if (!std::strcmp(argv[i], "--faults") && more) opt.fault_case_share = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--findings") && more) opt.findings_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--explain") && more) {
      hqpctl::test::explain_case(std::strtoull(argv[++i], nullptr, 10), stdout);
      return 0;
    } else if (!std::strcmp(argv[i], "--write") && i + 2 < argc) {
      const std::uint64_t seed = std::strtoull(argv[i + 1], nullptr, 10);
      const bool ok = hqpctl::test::write_hqp_file(hqpctl::test::make_case(seed).stack, argv[i + 2]);
      return ok ? 0 : 1;
    }
    else {
      std::fprintf(stderr, "usage: hqp_campaign [--cases N] [--seed S] [--brute-every K] [--print N] [--progress] [--faults SHARE] [--findings DIR] | --explain SEED | --write SEED FILE\n");
      return 2;
    }
  }
  const hqpctl::test::CampaignStats s = hqpctl::test::run_campaign(opt);
  hqpctl::test::print_campaign(s, stdout);
  return s.failed_cases == 0 ? 0 : 1;
}
