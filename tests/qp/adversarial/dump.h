#pragma once
// Failing cases as JSON in hqp_solve's QP format ({"P", "q", "r", "A", "l", "u"}; infinite
// bounds as +-1e20), plus an "expected" object: the ground truth, the verdict and everything
// the generator knew (x*, y*, x0, Farkas vector, direction), so that
//   build/host/bin/hqp_solve FILE.json
// reproduces the solve (a cold solve on a solver of larger capacity: same algorithm).
// Warm-start failures also get FILE.jsonl with the sequence up to the failing step
// (hqp_solve --sequence FILE.jsonl; it passes kUnchanged exactly when P and A repeat; the
// injected garbage warm starts are listed in "expected" but hqp_solve cannot replay them).
// Non-finite data entries (family 8) are written as null: JSON has no NaN or Inf, and
// hqp_solve rejects them as malformed input (exit code 2).
#include <cstdint>
#include <string>
#include <vector>

#include "case.h"
#include "judge.h"

namespace hqpctl::qp_adv {

/// One line of JSON (no trailing newline).
std::string case_json(const Case& c, const Outcome& o, std::uint64_t campaign_seed);
bool write_text(const std::string& path, const std::string& text);

}  // namespace hqpctl::qp_adv
