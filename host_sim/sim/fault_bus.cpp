#include "host_sim/sim/fault_bus.h"

#include <cmath>

#include "hal/mit/mit_codec.h"
#include "host_sim/sim/can_bits.h"
#include "host_sim/sim/lockstep.h"

namespace hqpctl::sim {
namespace {

long long to_cycles(double seconds, double dt) { return std::llround(seconds / dt); }

bool is_lockstep(const hal::CanFrame& f) {
  std::uint32_t k = 0;
  return is_lockstep_frame(f, kSyncId, &k) || is_lockstep_frame(f, kStepDoneId, &k);
}

bool kind_has_direction(FaultKind k) {
  return k == FaultKind::drop || k == FaultKind::delay || k == FaultKind::duplicate || k == FaultKind::corrupt;
}

hal::BusState from_counters(int tec, int rec) {
  if (tec >= 128 || rec >= 128) return hal::BusState::kErrorPassive;
  if (tec >= 96 || rec >= 96) return hal::BusState::kErrorWarning;
  return hal::BusState::kErrorActive;
}

}  // namespace

FaultBus::FaultBus(hal::CanBus& controller_inner, hal::CanBus& robot_inner, std::vector<FaultSpec> faults,
                   FaultBusOptions options)
    : controller_end_(*this, controller_inner, true),
      robot_end_(*this, robot_inner, false),
      faults_(std::move(faults)),
      opt_(std::move(options)),
      monitor_(opt_.command_limits, opt_.first_motor_id) {
  nodes_.assign(opt_.joint_limits.size() + 2, Node{});
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    ActiveFault a;
    a.spec = faults_[i];
    // One stream per fault: seed and position, mixed (splitmix64's constants) so neighbouring
    // seeds do not give related streams.
    std::uint64_t z = opt_.seed + 0x9E3779B97F4A7C15ull * (i + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    a.rng.seed(z ^ (z >> 31));
    a.start = to_cycles(a.spec.at, opt_.dt);
    a.end = a.spec.duration > 0.0 ? a.start + std::max(1LL, to_cycles(a.spec.duration, opt_.dt)) : -1;
    a.last.assign(opt_.joint_limits.size(), hal::CanFrame{});
    a.have_last.assign(opt_.joint_limits.size(), false);
    active_.push_back(a);
  }
}

// ---- the two ends ----

hal::TxStatus FaultBus::End::send(const hal::CanFrame& f) {
  if (is_lockstep(f)) {
    if (!controller_) wire_.send_floods(0xFFFFFFFFu);  // the cycle's flood precedes STEP_DONE
    return inner_.send(f);
  }
  return controller_ ? wire_.from_controller(f) : wire_.from_robot(f);
}

hal::RxStatus FaultBus::End::receive(hal::CanFrame& out, std::uint32_t timeout_us) {
  const hal::RxStatus s = inner_.receive(out, timeout_us);
  if (s == hal::RxStatus::kOk && !controller_) wire_.monitor_.check(out, wire_.cycle_);
  return s;
}

hal::BusState FaultBus::End::state() const {
  const hal::BusState inner = inner_.state();
  if (!controller_ || inner == hal::BusState::kBusOff || inner == hal::BusState::kLinkDown) return inner;
  const hal::BusState own = wire_.controller_state();
  return static_cast<int>(own) > static_cast<int>(inner) ? own : inner;
}

hal::BusState FaultBus::controller_state() const {
  if (node_off(kController)) return hal::BusState::kBusOff;
  return from_counters(nodes_[kController].tec, nodes_[kController].rec);
}

// ---- per cycle ----

void FaultBus::begin_cycle(long long k) {
  cycle_ = k;
  acted_in_cycle_ = 0;
  for (Node& n : nodes_) {
    if (n.off && n.recover_at >= 0 && k >= n.recover_at) n = Node{};  // rejoins with fresh counters
  }
  for (ActiveFault& a : active_) {
    a.flood_due = a.spec.kind == FaultKind::flood && live(a);
    if (a.spec.kind == FaultKind::bus_off && live(a)) note(a);
  }
  // Delayed frames due now, in the order they were held.
  for (std::size_t i = 0; i < held_.size();) {
    if (held_[i].release > k) {
      ++i;
      continue;
    }
    Held h = held_[i];
    held_.erase(held_.begin() + static_cast<std::ptrdiff_t>(i));
    if (transmit(h.frame, h.info) == Transmission::delivered) deliver(h.frame, h.info);
  }
}

long long FaultBus::first_fault_cycle() const {
  long long first = -1;
  for (const ActiveFault& a : active_) {
    if (a.activity.first_cycle >= 0 && (first < 0 || a.activity.first_cycle < first)) first = a.activity.first_cycle;
  }
  return first;
}

// ---- classification and matching ----

FaultBus::FrameInfo FaultBus::classify(const hal::CanFrame& f, FaultDirection dir) const {
  FrameInfo c;
  c.dir = dir;
  const auto nj = static_cast<std::uint32_t>(opt_.joint_limits.size());
  if (dir == FaultDirection::command) {
    c.sender = kController;
    if (!f.extended() && f.id >= opt_.first_motor_id && f.id < opt_.first_motor_id + nj) {
      c.joint = static_cast<int>(f.id - opt_.first_motor_id);
      c.receiver = joint_node(c.joint);
    }
    return c;
  }
  c.receiver = kController;
  if (!f.extended() && f.id == opt_.reply_can_id && f.len >= 1 && f.data[0] >= opt_.first_motor_id &&
      f.data[0] < opt_.first_motor_id + nj) {
    c.joint = static_cast<int>(f.data[0] - opt_.first_motor_id);
    c.sender = joint_node(c.joint);
  } else if (!f.extended() && f.id >= opt_.imu_base_id &&
             f.id < opt_.imu_base_id + static_cast<std::uint32_t>(opt_.imu_frames)) {
    c.imu = true;
    c.sender = static_cast<int>(nodes_.size()) - 1;
  }
  return c;
}

bool FaultBus::live(const ActiveFault& a) const {
  if (cycle_ < a.start || (a.end >= 0 && cycle_ >= a.end)) return false;
  return a.spec.count < 0 || a.activity.acted < a.spec.count;
}

bool FaultBus::matches(const ActiveFault& a, const FrameInfo& c) const {
  const FaultSpec& s = a.spec;
  if (kind_has_direction(s.kind)) {
    if (s.direction != FaultDirection::both && s.direction != c.dir) return false;
    if (s.joint == kAllJoints) return c.joint >= 0 || c.imu;
    return s.joint == kImuTarget ? c.imu : c.joint == s.joint;
  }
  // Drive-level kinds act on replies of drives.
  if (c.dir != FaultDirection::reply || c.joint < 0) return false;
  return s.joint == kAllJoints || c.joint == s.joint;
}

bool FaultBus::draw(ActiveFault& a) {
  if (a.spec.rate >= 1.0) return true;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return u(a.rng) < a.spec.rate;
}

void FaultBus::note(ActiveFault& a) {
  ++a.activity.acted;
  if (a.activity.first_cycle < 0) a.activity.first_cycle = cycle_;
  ++acted_in_cycle_;
}

bool FaultBus::node_off(int node) const {
  if (node < 0) return false;
  if (nodes_[static_cast<std::size_t>(node)].off) return true;
  for (const ActiveFault& a : active_) {
    if (a.spec.kind != FaultKind::bus_off || !live(a)) continue;
    if ((a.spec.node == kControllerNode ? kController : joint_node(a.spec.node)) == node) return true;
  }
  return false;
}

// ---- the frame paths ----

hal::TxStatus FaultBus::from_controller(const hal::CanFrame& f) {
  if (node_off(kController)) {
    ++stats_.lost_bus_off;
    ++acted_in_cycle_;
    return hal::TxStatus::kBusOff;
  }
  const FrameInfo c = classify(f, FaultDirection::command);
  work_.assign(1, f);
  apply_frame_faults(c);
  for (hal::CanFrame& g : work_) {
    const Transmission t = transmit(g, c);
    if (t == Transmission::sender_off) return hal::TxStatus::kBusOff;  // it went bus-off sending this frame
    if (t == Transmission::delivered) {
      const hal::TxStatus s = deliver(g, c);
      if (s != hal::TxStatus::kOk) return s;
    }
  }
  return hal::TxStatus::kOk;  // a frame the addressed drive did not hear was still acknowledged by the others
}

hal::TxStatus FaultBus::from_robot(const hal::CanFrame& f) {
  send_floods(f.id);  // foreign frames of higher priority (lower id) go first
  const FrameInfo c = classify(f, FaultDirection::reply);
  for (ActiveFault& a : active_) {  // frozen: remember what the drive said before the fault
    if (a.spec.kind != FaultKind::frozen || !matches(a, c)) continue;
    const auto j = static_cast<std::size_t>(c.joint);
    if (!live(a) || !a.have_last[j]) {
      a.last[j] = f;
      a.have_last[j] = true;
    }
  }
  work_.assign(1, f);
  apply_frame_faults(c);
  for (hal::CanFrame& g : work_) {
    if (transmit(g, c) == Transmission::delivered) deliver(g, c);
  }
  return hal::TxStatus::kOk;  // a drive never learns whether anyone received its reply
}

void FaultBus::apply_frame_faults(const FrameInfo& c) {
  for (ActiveFault& a : active_) {
    const FaultKind k = a.spec.kind;
    if (k == FaultKind::corrupt || k == FaultKind::flood || k == FaultKind::bus_off) continue;
    next_.clear();
    for (const hal::CanFrame& f : work_) {
      if (!apply_one(a, c, f, &next_)) next_.push_back(f);
    }
    work_.swap(next_);
  }
}

// Applies fault a to frame f; true when it acted (its output, if any, is in *out).
bool FaultBus::apply_one(ActiveFault& a, const FrameInfo& c, const hal::CanFrame& f, std::vector<hal::CanFrame>* out) {
  if (!live(a) || !matches(a, c)) return false;
  if (a.spec.kind == FaultKind::frozen && !a.have_last[static_cast<std::size_t>(c.joint)])
    return false;  // nothing to repeat yet
  if (!draw(a)) return false;
  note(a);
  if (trace_on_) trace_.push_back({cycle_, static_cast<int>(&a - active_.data()), c.joint, c.imu, c.dir, f.id});
  hal::CanFrame g = f;
  switch (a.spec.kind) {
    case FaultKind::drop:
      ++stats_.dropped;
      return true;
    case FaultKind::delay:
      held_.push_back({cycle_ + static_cast<long long>(a.spec.cycles), f, c});
      ++stats_.delayed;
      return true;
    case FaultKind::duplicate:
      out->push_back(f);
      out->push_back(f);
      ++stats_.duplicated;
      return true;
    case FaultKind::wrong_id:
      g.data[0] = static_cast<std::uint8_t>(opt_.first_motor_id + static_cast<std::uint32_t>(a.spec.as_joint));
      break;
    case FaultKind::frozen:
      g = a.last[static_cast<std::size_t>(c.joint)];
      g.timestamp_ns = f.timestamp_ns;
      break;
    case FaultKind::garbage:
      for (int i = 1; i < 6 && i < g.len; ++i) g.data[i] = static_cast<std::uint8_t>(a.rng() & 0xFFu);
      break;
    case FaultKind::spoof: {
      out->push_back(f);
      const hal::MitLimits& l = opt_.joint_limits[static_cast<std::size_t>(c.joint)];
      hal::MitReply r;
      if (hal::decode_mit_reply(l, f.data[0], f, r) == hal::MitDecodeStatus::kOk) {
        r.q += static_cast<float>(a.spec.offset);
        if (hal::encode_mit_reply(l, f.id, r, f.len == 8, g) != hal::MitEncodeStatus::kNonFinite) {
          out->push_back(g);
          ++stats_.spoofed;
        }
      }
      return true;
    }
    default:
      return false;
  }
  ++stats_.altered;
  out->push_back(g);
  return true;
}

// One frame on the wire from its sender: every attempt a corrupt fault hits is sampled with bit
// flips by the receiver; the CRC decides (can_bits.h).
FaultBus::Transmission FaultBus::transmit(hal::CanFrame& f, const FrameInfo& c) {
  Node* tx = c.sender >= 0 ? &nodes_[static_cast<std::size_t>(c.sender)] : nullptr;
  Node* rx = c.receiver >= 0 ? &nodes_[static_cast<std::size_t>(c.receiver)] : nullptr;
  const Node& ctrl = nodes_[kController];
  // Bounded: every failed attempt adds 8 to the sender's TEC, bus-off above 255 ends it.
  for (int attempt = 0; attempt < 64; ++attempt) {
    const bool sender_off = node_off(c.sender);
    if (sender_off || node_off(c.receiver)) {
      ++stats_.lost_bus_off;
      ++acted_in_cycle_;
      return sender_off ? Transmission::sender_off : Transmission::receiver_off;
    }
    ActiveFault* hit = nullptr;
    for (ActiveFault& a : active_) {
      if (!hit && a.spec.kind == FaultKind::corrupt && live(a) && matches(a, c) && draw(a)) hit = &a;
    }
    if (hit) note(*hit);
    if (!hit || flip_bits(f, hit->spec.bits, hit->rng) == FlipOutcome::undetected) {
      if (hit) ++stats_.corrupted_delivered;
      if (tx && tx->tec > 0) --tx->tec;
      if (rx && rx->rec > 0) --rx->rec;
      return Transmission::delivered;
    }
    ++stats_.crc_errors;
    if (rx && rx->rec < 255) ++rx->rec;  // REC: error passive from 128, never bus-off
    if (tx) {
      tx->tec += 8;
      if (tx->tec > 255 && !tx->off) {
        tx->off = true;
        tx->recover_at = hit->spec.recover >= 0.0 ? cycle_ + std::max(1LL, to_cycles(hit->spec.recover, opt_.dt)) : -1;
        ++stats_.bus_off_events;
      }
    }
    stats_.max_controller_tec = std::max(stats_.max_controller_tec, ctrl.tec);
    stats_.max_controller_rec = std::max(stats_.max_controller_rec, ctrl.rec);
  }
  return Transmission::sender_off;  // not reached: 33 failed attempts take any TEC past 255
}

hal::TxStatus FaultBus::deliver(const hal::CanFrame& f, const FrameInfo& c) {
  hal::CanBus& inner = c.dir == FaultDirection::command ? controller_end_.inner() : robot_end_.inner();
  return inner.send(f);
}

void FaultBus::send_floods(std::uint32_t before_id) {
  for (ActiveFault& a : active_) {
    if (!a.flood_due || a.spec.id >= before_id) continue;
    a.flood_due = false;
    if (node_off(kController)) continue;
    for (unsigned i = 0; i < a.spec.per_cycle; ++i) {
      hal::CanFrame g;
      g.id = a.spec.id;
      g.len = 8;
      g.data[0] = 0xEE;  // names no motor (a foreign device on the reply id stays foreign)
      const std::uint32_t n = flood_counter_++;
      for (int b = 0; b < 4; ++b) g.data[1 + b] = static_cast<std::uint8_t>(n >> (8 * b));
      robot_end_.inner().send(g);
      note(a);
      ++stats_.flood_frames;
    }
  }
}

}  // namespace hqpctl::sim
