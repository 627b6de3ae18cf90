#include "host_sim/sim/fault_table.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "firmware/control_loop/control_loop.h"
#include "hal/supervision/supervisor.h"

namespace hqpctl::sim {
namespace {

constexpr std::uint32_t kDeadline = hal::kFaultDeadline;
constexpr std::uint32_t kBusOff = hal::kFaultBusOff;
constexpr std::uint32_t kImu = firmware::kLoopFaultImu;
constexpr std::uint32_t kJump = hal::kFaultFeedbackJump;
constexpr std::uint32_t kRange = hal::kFaultFeedbackRange;
constexpr std::uint32_t kDuplicate = hal::kFaultFeedbackDuplicate;
constexpr std::uint32_t kStale = hal::kFaultFeedbackStale;
constexpr int kNj = firmware::kNumJoints;

FaultCase row(const char* faults, const char* what, long long damping_after, long long damped_after, int damped,
              std::uint32_t bits, FaultOutcome outcome, const char* scenario = "hold") {
  FaultCase c;
  c.faults = faults;
  c.scenario = scenario;
  c.what = what;
  c.expected = FaultResult{damping_after, damped_after, damped, bits, outcome};
  return c;
}

std::vector<std::string> split_specs(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string w; in >> w;) v.push_back(w);
  return v;
}

std::string cycles_text(long long n) { return n < 0 ? "—" : std::to_string(n); }

}  // namespace

const char* to_string(FaultOutcome o) {
  switch (o) {
    case FaultOutcome::stands:
      return "stands";
    case FaultOutcome::falls:
      return "falls";
    case FaultOutcome::damps:
      return "damps, sits down";
    case FaultOutcome::damps_partly:
      return "damps, one drive keeps its last setpoint";
    case FaultOutcome::stop_unsent:
      return "stop never reaches the drives: falls";
  }
  return "?";
}

// Seed 1, whole-body controller, scenario hold (standing), every fault from 0.5 s (cycle 500).
// The deadline rows follow from D = 3 (hal/supervision): the last reply is read in the cycle
// the fault starts, so cycles_since_reply reaches 3 three cycles later; the IMU deadline is 3
// too; bus-off is seen in the cycle it happens. The feedback rows (range, jump, duplicate) from
// N = 3 (hal/supervision/feedback_check.h): the first implausible reply, sent in the fault's
// first cycle, is read one cycle later, and damping comes N - 1 = 2 cycles after that.
const std::vector<FaultCase>& fault_cases() {
  static const std::vector<FaultCase> rows = {
      row("drop:at=0.5,joint=5,count=1", "one reply of the FR knee lost", -1, -1, 0, 0, FaultOutcome::stands),
      row("drop:at=0.5,joint=5,count=2", "two consecutive replies lost (the deadline tolerates D − 1 = 2)", -1, -1, 0,
          0, FaultOutcome::stands),
      row("drop:at=0.5,joint=5", "every FR knee reply lost", 3, 3, 12, kDeadline, FaultOutcome::damps),
      row("drop:at=0.5,dir=cmd,joint=5,count=2", "two commands lost (the drive answers only what it hears)", -1, -1, 0,
          0, FaultOutcome::stands),
      row("drop:at=0.5,rate=0.1", "10 % of all frames to the controller lost (replies and IMU)", 13, 13, 12, kDeadline,
          FaultOutcome::damps),
      row("drop:at=0.5,joint=imu", "the IMU stand-in's frames lost", 3, 3, 12, kImu, FaultOutcome::damps),
      row("delay:at=0.5,cycles=2", "every reply and IMU frame 2 cycles late", -1, -1, 0, 0, FaultOutcome::stands),
      row("delay:at=0.5,cycles=3", "every reply and IMU frame 3 cycles late (the IMU check runs first)", 3, 3, 12, kImu,
          FaultOutcome::damps),
      row("duplicate:at=0.5,joint=5,count=2",
          "the FR knee replies of two consecutive cycles arrive twice (N = 3 tolerates 2)", -1, -1, 0, 0,
          FaultOutcome::stands),
      row("duplicate:at=0.5", "every reply and IMU frame twice: two replies per drive and cycle", 3, 3, 12, kDuplicate,
          FaultOutcome::damps),
      row("duplicate:at=0.5,dir=cmd", "every command twice (each drive answers twice)", 3, 3, 12, kDuplicate,
          FaultOutcome::damps),
      row("corrupt:at=0.5,rate=0.01", "1 % of transmissions get a bit flip: CRC catches all, retransmitted", -1, -1, 0,
          0, FaultOutcome::stands),
      row("corrupt:at=0.5,rate=0.3,recover=0.02",
          "30 % of transmissions flipped: the controller's TEC passes 255 (bus-off); it rejoins 20 cycles later", 12,
          31, 12, kBusOff, FaultOutcome::damps),
      row("corrupt:at=0.5,rate=0.3", "as above without bus-off recovery", 12, -1, 0, kBusOff,
          FaultOutcome::stop_unsent),
      row("wrongid:at=0.5,joint=5,as=4", "FR knee replies name the FR hip flexion drive", 3, 3, 12,
          kDeadline | kJump | kDuplicate, FaultOutcome::damps),
      row("flood:at=0.5,id=0x000,n=60", "60 foreign frames per cycle on the reply id: the IMU frames are not read", 3,
          3, 12, kImu, FaultOutcome::damps),
      row("flood:at=0.5,id=0x097,n=100", "100 per cycle on 0x097 (after the IMU frames in priority)", -1, -1, 0, 0,
          FaultOutcome::stands),
      row("flood:at=0.5,id=0x050,n=200", "200 per cycle on 0x050: the acceptance filter drops them", -1, -1, 0, 0,
          FaultOutcome::stands),
      row("frozen:at=0.5,joint=5", "the FR knee repeats its last reply", -1, -1, 0, 0, FaultOutcome::stands),
      row("frozen:at=0.5,joint=all", "every drive repeats its last reply, standing still", -1, -1, 0, 0,
          FaultOutcome::stands),
      row("frozen:at=0.5,joint=all", "the same under the 8 N s pushes", 508, 508, 12, kStale, FaultOutcome::damps,
          "push"),
      row("frozen:at=0.5,joint=5", "the FR knee repeats its last reply under the pushes", 508, 508, 12, kStale,
          FaultOutcome::damps, "push"),
      row("garbage:at=0.5,joint=5,count=1", "one FR knee reply with random q, qd, τ", -1, -1, 0, 0,
          FaultOutcome::stands),
      row("garbage:at=0.5,joint=5", "every FR knee reply random", 3, 3, 12, kRange | kJump, FaultOutcome::damps),
      row("spoof:at=0.5,joint=5", "a second FR knee reply each cycle, q + 0.2 rad", 3, 3, 12, kJump | kDuplicate,
          FaultOutcome::damps),
      row("busoff:at=0.5,for=0.02", "the controller bus-off for 20 cycles", 0, 20, 12, kBusOff, FaultOutcome::damps),
      row("busoff:at=0.5,node=5", "the FR knee drive bus-off", 3, -1, 11, kDeadline, FaultOutcome::damps_partly),
  };
  return rows;
}

std::string fault_bit_names(std::uint32_t bits) {
  struct Name {
    std::uint32_t bit;
    const char* name;
  };
  static const Name names[] = {
      {hal::kFaultDeadline, "deadline"},
      {hal::kFaultDriveError, "drive error"},
      {hal::kFaultBusOff, "bus-off"},
      {hal::kFaultLinkDown, "link down"},
      {hal::kFaultNonFiniteCommand, "non-finite command"},
      {hal::kFaultRobotStop, "robot stop"},
      {hal::kFaultFeedbackRange, "feedback range"},
      {hal::kFaultFeedbackJump, "feedback jump"},
      {hal::kFaultFeedbackVelocity, "feedback velocity"},
      {hal::kFaultFeedbackTorque, "feedback torque"},
      {hal::kFaultFeedbackDuplicate, "duplicate reply"},
      {hal::kFaultFeedbackNonFinite, "non-finite feedback"},
      {hal::kFaultFeedbackStale, "stale feedback"},
      {firmware::kLoopFaultController, "controller"},
      {firmware::kLoopFaultImu, "IMU deadline"},
      {firmware::kLoopFaultConfig, "configuration"},
  };
  std::string s;
  std::uint32_t known = 0;
  for (const Name& n : names) {
    known |= n.bit;
    if (bits & n.bit) s += (s.empty() ? "" : ", ") + std::string(n.name);
  }
  if (bits & ~known) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "0x%x", bits & ~known);
    s += (s.empty() ? "" : ", ") + std::string(buf);
  }
  return s.empty() ? "—" : s;
}

FaultResult fault_result(const RunSummary& s) {
  FaultResult r;
  const long long t0 = s.bus_fault_cycle;
  if (s.damping_cycle >= 0 && t0 >= 0) r.damping_after = s.damping_cycle - t0;
  if (s.drives_damped_cycle >= 0 && t0 >= 0) r.drives_damped_after = s.drives_damped_cycle - t0;
  r.drives_damped = s.damping_cycle >= 0 ? s.max_drives_damped : 0;
  r.detected_by = s.fault_bits & ~static_cast<std::uint32_t>(hal::kFaultRobotStop);
  const bool standing = !s.fell && std::fabs(s.final_height_m - s.stand_height_m) < 0.02 && s.max_tilt_deg < 5.0;
  if (s.damping_cycle < 0) {
    r.outcome = standing ? FaultOutcome::stands : FaultOutcome::falls;
  } else if (s.drives_damped_cycle >= 0) {
    r.outcome = FaultOutcome::damps;
  } else {
    r.outcome = s.max_drives_damped > 0 ? FaultOutcome::damps_partly : FaultOutcome::stop_unsent;
  }
  return r;
}

FaultRun run_fault_case(const FaultCase& c, const std::string& out_dir) {
  FaultRun run;
  RunOptions o;
  if (!find_scenario(c.scenario, &o.scenario)) {
    run.rc = 2;
    run.summary.error = "unknown scenario " + c.scenario;
    return run;
  }
  for (const std::string& text : split_specs(c.faults)) {
    FaultSpec f;
    if (!parse_fault_spec(text, kNj, &f, &run.summary.error)) {
      run.rc = 2;
      return run;
    }
    o.faults.push_back(f);
  }
  o.seed = 1;
  o.log_timing = false;
  o.plot = false;
  o.out_dir = out_dir;
  o.quiet = true;
  run.rc = run_scenario(o, &run.summary);
  run.measured = fault_result(run.summary);
  return run;
}

std::string compare_results(const FaultResult& e, const FaultResult& m) {
  std::string d;
  auto field = [&d](const char* name, const std::string& want, const std::string& got) {
    if (want != got) d += std::string(d.empty() ? "" : "; ") + name + " documented " + want + ", measured " + got;
  };
  field("damping after", cycles_text(e.damping_after), cycles_text(m.damping_after));
  field("drives damped after", cycles_text(e.drives_damped_after), cycles_text(m.drives_damped_after));
  field("drives damped", std::to_string(e.drives_damped), std::to_string(m.drives_damped));
  field("detected by", fault_bit_names(e.detected_by), fault_bit_names(m.detected_by));
  field("outcome", to_string(e.outcome), to_string(m.outcome));
  return d;
}

std::string fault_table_markdown(const std::vector<FaultCase>& rows, const std::vector<FaultResult>& results) {
  std::string t =
      "| `--fault` | what happens | detected by | damping after (cycles) | every drive damped after (cycles) | outcome "
      "|\n"
      "|---|---|---|---:|---:|---|\n";
  for (std::size_t i = 0; i < rows.size() && i < results.size(); ++i) {
    const FaultCase& c = rows[i];
    const FaultResult& r = results[i];
    std::string damped = cycles_text(r.drives_damped_after);
    if (r.drives_damped_after < 0 && r.damping_after >= 0)
      damped = "never (" + std::to_string(r.drives_damped) + " of 12)";
    t += "| `" + c.faults + "`" + (c.scenario == "hold" ? "" : " (" + c.scenario + ")") + " | " + c.what + " | " +
         fault_bit_names(r.detected_by) + " | " + cycles_text(r.damping_after) + " | " + damped + " | " +
         to_string(r.outcome) + " |\n";
  }
  return t;
}

}  // namespace hqpctl::sim
