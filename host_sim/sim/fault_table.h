#pragma once
// The documented fault table: one row per bus fault, run on a short scenario, with the results
// the README states (cycles to the safe state, how many drives reach it, what detected it, the
// outcome). `hqp_sim --fault-table` runs every row and prints the table as measured (exit 1 if
// a row differs from what is documented here); tests/host_sim runs the rows, compares each with
// this table, and checks that host_sim/README.md holds exactly fault_table_markdown(). Host only.
#include <cstdint>
#include <string>
#include <vector>

#include "host_sim/sim/run.h"

namespace hqpctl::sim {

enum class FaultOutcome : int {
  stands = 0,        // no stop; the robot stands at the end (height within 2 cm, tilt < 5 deg)
  falls = 1,         // no stop; the robot fell or sagged
  damps = 2,         // stop; every drive got the damping setpoint (the robot sits down)
  damps_partly = 3,  // stop; some drive never got it (it keeps its last setpoint)
  stop_unsent = 4,   // stop decided, but no damping frame reached any drive
};

const char* to_string(FaultOutcome o);

struct FaultResult {
  long long damping_after = -1;        // cycles from the fault's first action to supervision's damping; -1 no stop
  long long drives_damped_after = -1;  // cycles to every drive holding damping; -1 never
  int drives_damped = 0;               // most drives holding damping at once (of 12)
  std::uint32_t detected_by = 0;       // latched fault bits, without kFaultRobotStop
  FaultOutcome outcome = FaultOutcome::stands;
};

struct FaultCase {
  std::string faults;    // --fault specs, space separated
  std::string scenario;  // hold: standing, faults from 0.5 s
  std::string what;      // what the fault does in this row (README text)
  FaultResult expected;  // documented, for seed 1 and the whole-body controller
};

// The rows, in README order.
const std::vector<FaultCase>& fault_cases();

struct FaultRun {
  FaultResult measured;
  RunSummary summary;
  int rc = 0;
};

// Runs one row (seed 1, WBC, no files unless out_dir is set).
FaultRun run_fault_case(const FaultCase& c, const std::string& out_dir = std::string());
FaultResult fault_result(const RunSummary& s);
// "" when equal, else what differs.
std::string compare_results(const FaultResult& expected, const FaultResult& measured);
// Names of fault bits: "deadline, IMU deadline".
std::string fault_bit_names(std::uint32_t bits);

// The README table (markdown) for rows with the given results.
std::string fault_table_markdown(const std::vector<FaultCase>& rows, const std::vector<FaultResult>& results);

}  // namespace hqpctl::sim
