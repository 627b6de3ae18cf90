// Every vcan0 check of the hal in ONE program, so the vcan runner boots User-Mode Linux once.
// Peers are independent: can-utils' candump (what really went on the wire) and cansend (frames
// we did not build), ip/tc for link and queue manipulation. Lockstep only: inside UML every
// syscall costs ~100x native, so there are no wall-clock control loops here.
//
// Output: one line per check "PASS|FAIL|SKIP <name>: detail", measured latencies, and a summary.
// Exit status: 0 when no check failed, 1 otherwise.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hal/joint/joint_dispatch.h"  // DispatchCounters
#include "hal/linux/socketcan_bus.h"
#include "hal/mit/mit_joint_driver.h"
#include "hal/sim/sim_mit_drive.h"

extern char** environ;

using namespace hqpctl::hal;

namespace {

const char* kIf = "vcan0";
int g_failed = 0, g_passed = 0, g_skipped = 0;

std::int64_t mono_ns();
std::int64_t g_check_start = 0;

void report(const char* verdict, const std::string& name, const std::string& detail) {
  const double s = static_cast<double>(mono_ns() - g_check_start) / 1e9;
  g_check_start = mono_ns();
  std::printf("%s %s [%.2f s]: %s\n", verdict, name.c_str(), s, detail.c_str());
  std::fflush(stdout);
}
void pass(const std::string& n, const std::string& d) {
  ++g_passed;
  report("PASS", n, d);
}
void fail(const std::string& n, const std::string& d) {
  ++g_failed;
  report("FAIL", n, d);
}
void skip(const std::string& n, const std::string& d) {
  ++g_skipped;
  report("SKIP", n, d);
}
// Changing the interface (txqueuelen, qdisc, down/up) needs CAP_NET_ADMIN: root here, always
// inside UML; a native run as a normal user skips those two checks instead of failing them.
bool can_admin_link() { return geteuid() == 0; }

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
void sleep_ms(int ms) {
  timespec ts{ms / 1000, (ms % 1000) * 1000000L};
  nanosleep(&ts, nullptr);
}

// Runs a command line through /bin/sh; returns its exit status.
int sh(const std::string& cmd) {
  const int r = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(r) ? WEXITSTATUS(r) : -1;
}

// Starts argv with stdout to `out_path`; returns the pid (or -1).
pid_t spawn_to_file(const std::vector<std::string>& args, const std::string& out_path) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int r = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return r == 0 ? pid : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// candump -L line body: "<ID>#<HEX>" (ID 3 hex digits standard, 8 extended; "R" for remote).
std::string candump_text(const CanFrame& f) {
  char buf[64];
  int n = f.extended() ? std::snprintf(buf, sizeof buf, "%08X#", f.id) : std::snprintf(buf, sizeof buf, "%03X#", f.id);
  std::string s(buf, static_cast<std::size_t>(n));
  if (f.remote()) return s + "R";
  for (int i = 0; i < f.len; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", f.data[i]);
    s += buf;
  }
  return s;
}

// "<value> <unit>" with `digits` decimals.
std::string fmt(double a, int digits, const char* unit) {
  char b[128];
  std::snprintf(b, sizeof b, "%.*f %s", digits, a, unit);
  return b;
}

// Receives until a frame with `id` arrives or timeout; true if found.
bool receive_id(SocketCanBus& bus, std::uint32_t id, CanFrame& out, int timeout_ms) {
  const std::int64_t end = mono_ns() + timeout_ms * 1000000LL;
  while (mono_ns() < end) {
    if (bus.receive(out, 20000) == RxStatus::kOk && out.id == id) return true;
  }
  return false;
}

std::string tmp_path(const char* name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/hqpctl_vcan_" + std::to_string(getpid()) + "_" + name;
}

// ---------------------------------------------------------------------------------------------

void check_candump_sees_our_frames() {
  const std::string name = "candump_sees_exact_frames";
  SocketCanBus bus;
  if (bus.open(kIf) != SocketCanOpenStatus::kOk) return fail(name, "open failed");
  const std::string out = tmp_path("candump.log");
  const pid_t pid = spawn_to_file({"candump", "-L", kIf}, out);
  if (pid < 0) return fail(name, "cannot start candump");
  // Handshake: candump is ready once it logged a probe frame.
  const std::uint8_t probe_b[1] = {0x5A};
  const CanFrame probe = make_frame(0x7FF, probe_b, 1);
  bool ready = false;
  for (int i = 0; i < 200 && !ready; ++i) {
    bus.send(probe);
    sleep_ms(50);
    ready = slurp(out).find("7FF#5A") != std::string::npos;
  }
  if (!ready) {
    kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
    return fail(name, "candump never logged the probe frame");
  }
  std::vector<CanFrame> frames;
  const std::uint8_t b8[8] = {0xDE, 0xAD, 0xBE, 0xEF, 0x00, 0x01, 0x80, 0xFF};
  frames.push_back(make_frame(0x123, b8, 8));
  frames.push_back(make_frame(0x1ABCDE01, b8, 3, true));
  frames.push_back(make_frame(0x000, b8, 0));
  CanFrame rtr = make_frame(0x456, b8, 0);
  rtr.flags = CanFrame::kRemote;
  frames.push_back(rtr);
  JointCommand c;
  c.q_des = 1.0f;
  c.qd_des = 10.0f;
  c.kp = 100.0f;
  c.kd = 1.0f;
  c.tau_ff = -3.0f;
  CanFrame mit;
  encode_mit_command(mit_limits_for(MitDriveModel::kAk80_6_V2), 0x05, c, mit);
  frames.push_back(mit);
  frames.push_back(make_mit_special(0x05, MitFrameKind::kEnterMotorMode));
  for (const auto& f : frames) {
    if (bus.send(f) != TxStatus::kOk) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
      return fail(name, "send failed");
    }
  }
  const std::uint8_t end_b[1] = {0xEE};
  bus.send(make_frame(0x7FE, end_b, 1));
  std::string log;
  for (int i = 0; i < 200; ++i) {
    log = slurp(out);
    if (log.find("7FE#EE") != std::string::npos) break;
    sleep_ms(50);
  }
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  // Lines between the last probe and the end marker, in order.
  std::vector<std::string> got;
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    const auto sp = line.rfind(' ');
    const std::string body = sp == std::string::npos ? line : line.substr(sp + 1);
    if (body == "7FF#5A") {
      got.clear();
      continue;
    }
    if (body == "7FE#EE") break;
    if (line.find(std::string(" ") + kIf + " ") == std::string::npos) continue;
    got.push_back(body);
  }
  std::string detail;
  bool ok = got.size() == frames.size();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string want = candump_text(frames[i]);
    const std::string have = i < got.size() ? got[i] : "<missing>";
    if (want != have) ok = false;
    detail += have + (i + 1 < frames.size() ? " " : "");
  }
  std::remove(out.c_str());
  ok ? pass(name, detail) : fail(name, "candump saw: " + detail);
}

void check_cansend_reaches_us() {
  const std::string name = "cansend_frames_reach_us_filtered_and_stamped";
  const CanFilter filters[] = {{0x321, 0x7FF, false}, {0x18FF0001, 0x1FFFFFFF, true}};
  SocketCanOptions opt;
  opt.filters = CanFilterList{filters, 2};
  SocketCanBus bus;
  if (bus.open(kIf, opt) != SocketCanOpenStatus::kOk) return fail(name, "open failed");
  const std::int64_t t0 = SocketCanBus::clock_ns();
  // One shell for all four: every fork+exec costs ~0.3 s inside UML.
  const std::string cs = std::string("cansend ") + kIf + " ";
  if (sh("sh -c '" + cs + "222#00 && " + cs + "321#0102030405060708 && " + cs + "18FF0001#AA && " + cs + "321#R'") !=
      0) {  // 222#00 must be filtered out
    return fail(name, "cansend failed");
  }
  const std::int64_t t1 = SocketCanBus::clock_ns();
  CanFrame f[3];
  for (auto& x : f) {
    if (bus.receive(x, 500000) != RxStatus::kOk) return fail(name, "a frame did not arrive");
  }
  CanFrame extra;
  const bool leaked = bus.receive(extra, 50000) == RxStatus::kOk;
  const bool ok = f[0].id == 0x321 && !f[0].extended() && f[0].len == 8 && f[0].data[0] == 1 && f[0].data[7] == 8 &&
                  f[1].id == 0x18FF0001 && f[1].extended() && f[1].len == 1 && f[1].data[0] == 0xAA &&
                  f[2].id == 0x321 && f[2].remote() && !leaked && f[0].timestamp_ns >= t0 && f[0].timestamp_ns <= t1 &&
                  f[1].timestamp_ns >= f[0].timestamp_ns;
  const std::string detail = candump_text(f[0]) + " " + candump_text(f[1]) + " " + candump_text(f[2]) +
                             (leaked ? " (filtered frame leaked: " + candump_text(extra) + ")" : ", 222#00 filtered") +
                             ", SO_TIMESTAMPNS within the send window";
  ok ? pass(name, detail) : fail(name, detail);
}

void check_error_frames_map_to_state() {
  const std::string name = "error_frames_map_to_bus_state";
  SocketCanBus bus;
  if (bus.open(kIf) != SocketCanOpenStatus::kOk) return fail(name, "open failed");
  // Error frames as a CAN controller driver reports them, written by a plain raw socket (not
  // our code): bus-off, restarted, controller RX-passive. A data frame after each one makes
  // receive() return, so the state can be read after every step.
  const int raw = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(kIf));
  if (raw < 0 || bind(raw, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) return fail(name, "raw socket");
  auto inject = [&](canid_t id, std::uint8_t d1) {
    can_frame e{};
    e.can_id = id;
    e.len = 8;
    e.data[1] = d1;
    can_frame m{};
    m.can_id = 0x7A1;
    m.len = 1;
    return write(raw, &e, sizeof e) == static_cast<ssize_t>(sizeof e) &&
           write(raw, &m, sizeof m) == static_cast<ssize_t>(sizeof m);
  };
  CanFrame f;
  const bool w1 = inject(CAN_ERR_FLAG | CAN_ERR_BUSOFF, 0);
  const bool r1 = bus.receive(f, 500000) == RxStatus::kOk && f.id == 0x7A1;
  const BusState s1 = bus.state();
  const bool w2 = inject(CAN_ERR_FLAG | CAN_ERR_RESTARTED, 0);
  const bool r2 = bus.receive(f, 500000) == RxStatus::kOk && f.id == 0x7A1;
  const BusState s2 = bus.state();
  const bool w3 = inject(CAN_ERR_FLAG | CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  const bool r3 = bus.receive(f, 500000) == RxStatus::kOk && f.id == 0x7A1;
  const BusState s3 = bus.state();
  ::close(raw);
  if (!(w1 && w2 && w3 && r1 && r2 && r3)) return fail(name, "injecting/receiving failed");
  const BusCounters c = bus.counters();
  const bool ok = s1 == BusState::kBusOff && s2 == BusState::kErrorActive && s3 == BusState::kErrorPassive &&
                  c.error_frames == 3 && c.bus_off_events == 1 && c.rx_frames == 3;
  const std::string d = "states " + std::to_string(int(s1)) + "," + std::to_string(int(s2)) + "," +
                        std::to_string(int(s3)) + " (want 3,0,2), error_frames " + std::to_string(c.error_frames);
  ok ? pass(name, d) : fail(name, d);
}

std::string stats(std::vector<double>& us) {
  std::sort(us.begin(), us.end());
  char b[160];
  std::snprintf(b, sizeof b, "n %zu, median %.0f us, p90 %.0f us, max %.0f us", us.size(), us[us.size() / 2],
                us[us.size() * 9 / 10], us.back());
  return b;
}

void check_raw_round_trip_latency() {
  const std::string name = "raw_frame_round_trip_latency";
  SocketCanBus a, b;
  const CanFilter fa[] = {{0x201, 0x7FF, false}};
  const CanFilter fb[] = {{0x200, 0x7FF, false}};
  SocketCanOptions oa, ob;
  oa.filters = CanFilterList{fa, 1};
  ob.filters = CanFilterList{fb, 1};
  if (a.open(kIf, oa) != SocketCanOpenStatus::kOk || b.open(kIf, ob) != SocketCanOpenStatus::kOk) {
    return fail(name, "open failed");
  }
  std::vector<double> us;
  const std::uint8_t p[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  for (int i = 0; i < 300; ++i) {
    const std::int64_t t = mono_ns();
    CanFrame f;
    // 2 s timeouts: only a lost frame may fail this, not a stall of a loaded machine (70 ms seen).
    if (a.send(make_frame(0x200, p, 8)) != TxStatus::kOk || b.receive(f, 2000000) != RxStatus::kOk ||
        b.send(make_frame(0x201, p, 8)) != TxStatus::kOk || a.receive(f, 2000000) != RxStatus::kOk) {
      return fail(name, "lost a frame at round trip " + std::to_string(i));
    }
    us.push_back(static_cast<double>(mono_ns() - t) / 1000.0);
  }
  pass(name, stats(us) + " (2 frames, 2 sockets, route " +
                 (std::getenv("HQPCTL_VCAN_ROUTE") ? std::getenv("HQPCTL_VCAN_ROUTE") : "?") + ")");
}

void check_sim_drive_and_joint_driver() {
  const std::string name = "mit_driver_and_sim_drive_enable_command_reply_disable";
  const MitLimits lim = mit_limits_for(MitDriveModel::kAk80_6_V2);
  const CanFilter host_f[] = {{0x000, 0x7FF, false}};   // replies on the master id
  const CanFilter drive_f[] = {{0x009, 0x7FF, false}};  // commands to motor 9
  SocketCanOptions ho, dopt;
  ho.filters = CanFilterList{host_f, 1};
  dopt.filters = CanFilterList{drive_f, 1};
  SocketCanBus host, drive_bus;
  if (host.open(kIf, ho) != SocketCanOpenStatus::kOk || drive_bus.open(kIf, dopt) != SocketCanOpenStatus::kOk) {
    return fail(name, "open failed");
  }
  MitDriverConfig dc;
  dc.motor_id = 9;
  dc.limits = lim;
  MitJointDriver driver(host, dc);
  SimMitDriveConfig sc;
  sc.motor_id = 9;
  sc.limits = lim;
  SimMitDrive drive(sc);
  drive.set_plant_state(0.25f, -1.0f);
  DispatchCounters dispatch;
  // One lockstep exchange: the drive waits for our frame, answers; we wait for the answer.
  auto exchange = [&]() -> bool {
    CanFrame f;
    if (drive_bus.receive(f, 2000000) != RxStatus::kOk || !drive.handle(f, drive_bus)) return false;
    const std::uint32_t before = driver.state().replies;
    for (int i = 0; i < 40 && driver.state().replies == before; ++i) {
      CanFrame r;
      if (host.receive(r, 50000) == RxStatus::kOk) {
        FrameMatch m = driver.on_frame(r);
        if (m == FrameMatch::kAccepted) ++dispatch.accepted;
      }
    }
    return driver.state().replies == before + 1;
  };
  std::string step;
  bool ok = true;
  step = "enable";
  ok = ok && driver.enable() == TxStatus::kOk && exchange() && drive.motor_mode() && driver.state().enabled;
  JointCommand c;
  c.q_des = 0.5f;
  c.kp = 20.0f;
  c.kd = 0.5f;
  c.tau_ff = 0.1f;
  if (ok) step = "command";
  ok = ok && driver.command(c) == CommandStatus::kSent && exchange();
  // Expected torque at the drive, from the law on the quantised setpoint and plant state.
  const float tau_expected = 20.0f * (0.5f - 0.25f) + 0.5f * (0.0f + 1.0f) + 0.1f;
  const float tau_at_drive = drive.torque();
  ok = ok && std::fabs(tau_at_drive - tau_expected) < 0.05f && std::fabs(driver.state().q - 0.25f) < 1e-3f &&
       std::fabs(driver.state().qd + 1.0f) < 0.04f && std::fabs(driver.state().tau - drive.torque()) < 0.01f;
  if (ok) step = "disable";
  ok = ok && driver.disable() == TxStatus::kOk && exchange() && !drive.motor_mode() && !driver.state().enabled;
  // Latency of the whole driver path: command -> drive -> reply -> driver, lockstep.
  std::vector<double> us;
  if (ok) {
    step = "latency";
    driver.enable();
    ok = exchange();
    for (int i = 0; i < 200 && ok; ++i) {
      const std::int64_t t = mono_ns();
      ok = driver.command(c) == CommandStatus::kSent && exchange();
      us.push_back(static_cast<double>(mono_ns() - t) / 1000.0);
    }
    driver.disable();
    exchange();
  }
  if (!ok) return fail(name, "failed at " + step);
  pass(name, "drive applies " + fmt(static_cast<double>(tau_at_drive), 3, "N*m") +
                 " (law: " + fmt(static_cast<double>(tau_expected), 3, "N*m") +
                 "), driver reads it back; command->reply " + stats(us));
}

void check_full_tx_queue_never_blocks() {
  const std::string name = "full_tx_queue_never_blocks";
  if (!can_admin_link()) return skip(name, "needs root to change txqueuelen/qdisc");
  // txqueuelen 1 plus a qdisc that holds frames (netem delay), so the queue is really full:
  // vcan's default qdisc is noqueue and would never report ENOBUFS.
  // One shell (fork+exec is slow in UML): 0 = both set, 11 = no netem, anything else = failure.
  const std::string ifs = kIf;
  const int setup = sh("sh -c 'modprobe sch_netem 2>/dev/null; ip link set " + ifs + " txqueuelen 1 || exit 10; " +
                       "tc qdisc replace dev " + ifs + " root netem delay 1000ms limit 1 || exit 11'");
  if (setup != 0 && setup != 11) return fail(name, "ip link set txqueuelen failed");
  const bool netem = setup == 0;
  SocketCanOptions opt;
  opt.tx_retries = 2;
  opt.tx_retry_wait_us = 100;
  SocketCanBus bus;
  if (bus.open(kIf, opt) != SocketCanOpenStatus::kOk) return fail(name, "open failed");
  const std::uint8_t p[8] = {0};
  int full = 0, ok_count = 0, other = 0;
  double worst_ms = 0;
  for (int i = 0; i < 40; ++i) {
    const std::int64_t t = mono_ns();
    const TxStatus s = bus.send(make_frame(0x100, p, 8));
    const double ms = static_cast<double>(mono_ns() - t) / 1e6;
    worst_ms = std::max(worst_ms, ms);
    if (s == TxStatus::kOk)
      ++ok_count;
    else if (s == TxStatus::kTxFull)
      ++full;
    else
      ++other;
  }
  const BusCounters c = bus.counters();
  sh("sh -c 'tc qdisc del dev " + ifs + " root; ip link set " + ifs + " txqueuelen 1000'");
  // (deleting the qdisc dropped what it held: no need to wait for the delay)
  const bool after_ok = bus.send(make_frame(0x100, p, 8)) == TxStatus::kOk;
  // Bound: retries * wait = 0.2 ms, plus 3 syscalls. 300 ms allows for UML's slow syscalls on a
  // heavily loaded machine (64 ms seen at load average 13) while still catching a write that
  // blocks until netem releases the queue (1000 ms here).
  const bool bounded = worst_ms < 300.0;
  const std::string d = std::to_string(ok_count) + " ok, " + std::to_string(full) + " kTxFull (" +
                        std::to_string(c.tx_retries) + " retries), worst send " + fmt(worst_ms, 2, "ms") +
                        (netem ? ", netem holding" : ", no netem: txqueuelen 1 only") +
                        (after_ok ? ", sends ok after the queue drained" : ", NOT ok after draining");
  if (!bounded || other != 0 || !after_ok || (netem && full == 0)) return fail(name, d);
  pass(name, d);
}

void check_link_down_detected_and_recovered() {
  const std::string name = "link_down_detected_and_recovered";
  if (!can_admin_link()) return skip(name, "needs root to take the interface down");
  SocketCanBus bus, peer;
  if (bus.open(kIf) != SocketCanOpenStatus::kOk || peer.open(kIf) != SocketCanOpenStatus::kOk) {
    return fail(name, "open failed");
  }
  const std::uint8_t p[2] = {0xAB, 0xCD};
  if (bus.send(make_frame(0x111, p, 2)) != TxStatus::kOk) return fail(name, "send before down failed");
  if (sh(std::string("ip link set ") + kIf + " down") != 0) return fail(name, "ip link set down failed");
  const std::int64_t t = mono_ns();
  const TxStatus s_down = bus.send(make_frame(0x111, p, 2));
  CanFrame f;
  const RxStatus r_down = peer.receive(f, 100000);  // the peer sees it too (its pending error)
  const double send_ms = static_cast<double>(mono_ns() - t) / 1e6;
  const BusState st_down = bus.state();
  const TxStatus s_again = bus.send(make_frame(0x111, p, 2));  // still down: immediate kLinkDown
  sh(std::string("ip link set ") + kIf + " up");
  const TxStatus s_up = bus.send(make_frame(0x112, p, 2));
  const bool peer_gets = receive_id(peer, 0x112, f, 1000);
  const BusCounters c = bus.counters();
  const bool ok = s_down == TxStatus::kLinkDown && st_down == BusState::kLinkDown && s_again == TxStatus::kLinkDown &&
                  r_down == RxStatus::kLinkDown && s_up == TxStatus::kOk && peer_gets &&
                  bus.state() == BusState::kErrorActive && c.link_down_events == 1 && c.link_recoveries == 1;
  const std::string d = std::string("down: send ") + std::to_string(int(s_down)) + " (kLinkDown=3), peer receive " +
                        std::to_string(int(r_down)) + " (kLinkDown=2), in " + fmt(send_ms, 2, "ms") + "; up: send " +
                        std::to_string(int(s_up)) + ", peer got it " + (peer_gets ? "yes" : "no") + ", recoveries " +
                        std::to_string(c.link_recoveries);
  ok ? pass(name, d) : fail(name, d);
}

void check_interface_recreated_rebinds() {
  const std::string name = "interface_recreated_rebinds";
  if (!can_admin_link()) return skip(name, "needs root to delete and re-create the interface");
  SocketCanBus bus, peer;
  if (bus.open(kIf) != SocketCanOpenStatus::kOk || peer.open(kIf) != SocketCanOpenStatus::kOk) {
    return fail(name, "open failed");
  }
  const unsigned old_index = if_nametoindex(kIf);
  const std::string ifs = kIf;
  if (sh("sh -c 'ip link del " + ifs + " && ip link add dev " + ifs + " type vcan && ip link set up " + ifs + "'") !=
      0) {
    return fail(name, "ip link del/add failed");
  }
  const unsigned new_index = if_nametoindex(kIf);
  const std::uint8_t p[1] = {0x13};
  // Both sockets were bound to the old index: the call that meets the dead binding reports
  // kLinkDown, the next one re-binds to the new interface by name.
  const TxStatus s1 = bus.send(make_frame(0x113, p, 1));
  CanFrame f;
  const RxStatus r1 = peer.receive(f, 100000);
  const bool peer_up = peer.check_link();
  const TxStatus s2 = bus.send(make_frame(0x113, p, 1));
  const bool got = receive_id(peer, 0x113, f, 1000);
  const bool ok = old_index != new_index && s1 == TxStatus::kLinkDown && r1 == RxStatus::kLinkDown && peer_up &&
                  s2 == TxStatus::kOk && got && bus.counters().link_recoveries == 1;
  const std::string d = "index " + std::to_string(old_index) + " -> " + std::to_string(new_index) + ", first send " +
                        std::to_string(int(s1)) + ", peer receive " + std::to_string(int(r1)) + ", then send " +
                        std::to_string(int(s2)) + ", peer got it " + (got ? "yes" : "no");
  ok ? pass(name, d) : fail(name, d);
}

}  // namespace

int main() {
  std::printf("hal vcan checks on %s (route %s)\n", kIf,
              std::getenv("HQPCTL_VCAN_ROUTE") ? std::getenv("HQPCTL_VCAN_ROUTE") : "unknown");
  SocketCanBus probe;
  const SocketCanOpenStatus s = probe.open(kIf);
  if (s != SocketCanOpenStatus::kOk) {
    std::printf("FAIL open: SocketCanBus::open(%s) = %d (errno %d)\n", kIf, int(s), probe.last_errno());
    return 1;
  }
  probe.close();
  g_check_start = mono_ns();
  check_candump_sees_our_frames();
  check_cansend_reaches_us();
  check_error_frames_map_to_state();
  check_raw_round_trip_latency();
  check_sim_drive_and_joint_driver();
  check_full_tx_queue_never_blocks();
  check_link_down_detected_and_recovered();  // last two: they take the interface down
  check_interface_recreated_rebinds();
  std::printf("summary: %d passed, %d failed, %d skipped\n", g_passed, g_failed, g_skipped);
  return g_failed == 0 ? 0 : 1;
}
