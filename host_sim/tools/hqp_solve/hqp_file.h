#pragma once
// Extension point of hqp_solve for hierarchical problems. A JSON document with a top-level
// "levels" key is handed to run_hqp_file() instead of the single-QP path. main.cpp provides a
// weak default that reports "not supported"; the HQP support defines the real one in its own
// .cpp file in this folder (picked up automatically by CMakeLists.txt).
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "core/hqp/stack.h"

namespace hqpctl::tools {

inline constexpr int kHqpMaxNx = 200;     // host capacity: variables
inline constexpr int kHqpMaxLevels = 16;  // levels
inline constexpr int kHqpMaxEq = 400;     // equality rows, all levels
inline constexpr int kHqpMaxIn = 400;     // inequality rows, all levels
using HostHqpStack = hqp::Stack<double, kHqpMaxNx, kHqpMaxLevels, kHqpMaxEq, kHqpMaxIn>;

/// Malformed HQP file (the message names the field).
struct HqpInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ToolOptions {
  std::string path;                   ///< the FILE.json argument (or the --sequence file)
  int repeat = 0;                     ///< --repeat N (0: not given)
  bool sequence = false;              ///< true when called per line of --sequence FILE.jsonl
  std::string mode = "hierarchical";  ///< --mode hierarchical|weighted|nullspace (HQP files)
};

/// Thread CPU time in microseconds (what every *_time_us field reports).
double thread_cpu_time_us();

/// Parses `doc` into `stack`. Throws HqpInputError (or a JSON type error) on malformed input;
/// otherwise every size is within capacity and every row was added.
void load_hqp(const nlohmann::json& doc, HostHqpStack& stack);

/// Solves the hierarchical problem in `doc`, prints its JSON result line to stdout.
/// Returns the process exit code: 0 ok, 2 malformed input (after a one-line stderr message).
int run_hqp_file(const nlohmann::json& doc, const ToolOptions& opts);

}  // namespace hqpctl::tools
