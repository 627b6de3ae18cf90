// libFuzzer target: host_sim/sim/lockstep.h, the SYNC / STEP_DONE frames and the controller's
// lockstep view of the bus.
//
// Input: a script of operations on a LockstepControllerBus over a scripted inner bus:
//   push a fuzzed frame / a STEP_DONE(k) / an inner receive error, receive, end_cycle, set time.
// Properties, against a reference model written here from the header's protocol description:
//   - make_lockstep_frame / is_lockstep_frame round-trip every id and cycle; only a standard
//     4-byte data frame with the id is a lockstep frame (remote, error, extended are not);
//   - receive() hands out exactly the inner frames before STEP_DONE, stamped with the
//     simulated time, never STEP_DONE itself, and kTimeout once the cycle is done (without
//     reading further inner frames);
//   - status() is out_of_step after a STEP_DONE with another cycle number, timeout after a
//     silent inner bus, bus_error after an inner error; end_cycle() first reads the cycle's
//     unread frames away (counted in unread()) until the cycle is done, then sends SYNC(cycle).
#include <cstdint>
#include <cstring>
#include <initializer_list>

#include "fuzz_support.h"
#include "host_sim/sim/lockstep.h"

using hqpctl::fuzz::Reader;
using namespace hqpctl;

namespace {

constexpr int kQueue = 64;

class ScriptBus final : public hal::CanBus {
 public:
  struct Item {
    hal::CanFrame f;
    hal::RxStatus s;
  };
  bool push(const hal::CanFrame& f, hal::RxStatus s) {
    if (n_ == kQueue) return false;
    q_[(head_ + n_++) % kQueue] = {f, s};
    return true;
  }
  hal::TxStatus send(const hal::CanFrame& f) override {
    last_sent_ = f;
    ++sent_;
    return hal::TxStatus::kOk;
  }
  hal::RxStatus receive(hal::CanFrame& out, std::uint32_t) override {
    ++reads_;
    if (n_ == 0) return hal::RxStatus::kTimeout;
    const Item it = q_[head_];
    head_ = (head_ + 1) % kQueue;
    --n_;
    if (it.s == hal::RxStatus::kOk) out = it.f;
    return it.s;
  }
  hal::BusState state() const override { return hal::BusState::kErrorActive; }
  hal::BusCounters counters() const override { return {}; }
  int size() const { return n_; }
  const Item& front() const { return q_[head_]; }
  const Item& at(int i) const { return q_[(head_ + i) % kQueue]; }
  hal::CanFrame last_sent_{};
  int sent_ = 0;
  int reads_ = 0;

 private:
  Item q_[kQueue];
  int head_ = 0;
  int n_ = 0;
};

hal::CanFrame read_frame(Reader& in) {
  hal::CanFrame f;
  const std::uint8_t sel = in.u8();
  f.id = (sel & 1u) ? (sim::kSyncId + (sel >> 1) % 3u) : (in.u32() & hal::CanFrame::kExtendedIdMask);
  f.flags = in.u8() & (hal::CanFrame::kExtended | hal::CanFrame::kRemote | hal::CanFrame::kError);
  f.len = in.u8() % 10u;
  in.bytes(f.data, 8);
  f.timestamp_ns = 12345;
  return f;
}

bool ref_is_lockstep(const hal::CanFrame& f, std::uint32_t id, std::uint32_t& cycle) {
  if (f.flags != 0 || f.id != id || f.len != 4) return false;
  cycle = static_cast<std::uint32_t>(f.data[0]) | (static_cast<std::uint32_t>(f.data[1]) << 8) |
          (static_cast<std::uint32_t>(f.data[2]) << 16) | (static_cast<std::uint32_t>(f.data[3]) << 24);
  return true;
}

void frame_properties(const hal::CanFrame& f, std::uint32_t k) {
  for (std::uint32_t id : {sim::kSyncId, sim::kStepDoneId}) {
    std::uint32_t got = ~k;
    FUZZ_CHECK(sim::is_lockstep_frame(sim::make_lockstep_frame(id, k), id, &got) && got == k);
    std::uint32_t ref = 0, dut = 0;
    const bool want = ref_is_lockstep(f, id, ref);
    FUZZ_CHECK(sim::is_lockstep_frame(f, id, &dut) == want);
    if (want) FUZZ_CHECK(dut == ref);
  }
}

// The reference: what the header says the controller's bus does, state by state.
struct Reference {
  std::uint32_t cycle = 0, expected = 0;
  bool done = true;  // start(): nothing to wait for
  std::int64_t now = 0;
  sim::LockstepStatus status = sim::LockstepStatus::ok;

  void receive(ScriptBus& inner, sim::LockstepControllerBus& bus) {
    const int reads = inner.reads_;
    const bool had = inner.size() > 0;
    const ScriptBus::Item next = had ? inner.front() : ScriptBus::Item{hal::CanFrame{}, hal::RxStatus::kTimeout};
    hal::CanFrame out;
    out.id = 0x7FF;
    const hal::RxStatus s = bus.receive(out, 0);
    if (done) {
      FUZZ_CHECK(s == hal::RxStatus::kTimeout && inner.reads_ == reads && out.id == 0x7FF);
      return;
    }
    FUZZ_CHECK(inner.reads_ == reads + 1);
    std::uint32_t k = 0;
    if (next.s != hal::RxStatus::kOk) {
      FUZZ_CHECK(s == next.s);
      status = next.s == hal::RxStatus::kTimeout ? sim::LockstepStatus::timeout : sim::LockstepStatus::bus_error;
      done = true;
    } else if (ref_is_lockstep(next.f, sim::kStepDoneId, k)) {
      FUZZ_CHECK(s == hal::RxStatus::kTimeout && out.id == 0x7FF);
      if (k != expected) status = sim::LockstepStatus::out_of_step;
      done = true;
    } else {
      FUZZ_CHECK(s == hal::RxStatus::kOk);
      FUZZ_CHECK(hal::same_frame(out, next.f) && out.timestamp_ns == now);
    }
  }

  std::uint64_t unread = 0;

  // end_cycle() first discards the cycle's unread frames: it reads on until the cycle is done
  // (STEP_DONE, a timeout of the silent inner bus, or an inner error), counting the data
  // frames it throws away; then SYNC(cycle).
  void end_cycle(ScriptBus& inner, sim::LockstepControllerBus& bus) {
    const int sent = inner.sent_;
    const int reads = inner.reads_;
    int expect_reads = 0;
    for (int i = 0; !done; ++i) {
      ++expect_reads;
      const ScriptBus::Item next =
          i < inner.size() ? inner.at(i) : ScriptBus::Item{hal::CanFrame{}, hal::RxStatus::kTimeout};
      std::uint32_t k = 0;
      if (next.s != hal::RxStatus::kOk) {
        status = next.s == hal::RxStatus::kTimeout ? sim::LockstepStatus::timeout : sim::LockstepStatus::bus_error;
        done = true;
      } else if (ref_is_lockstep(next.f, sim::kStepDoneId, k)) {
        if (k != expected) status = sim::LockstepStatus::out_of_step;
        done = true;
      } else {
        ++unread;
      }
    }
    bus.end_cycle();
    FUZZ_CHECK(inner.reads_ == reads + expect_reads);
    FUZZ_CHECK(bus.unread() == unread);
    FUZZ_CHECK(inner.sent_ == sent + 1);
    FUZZ_CHECK(hal::same_frame(inner.last_sent_, sim::make_lockstep_frame(sim::kSyncId, cycle)));
    expected = cycle++;
    done = false;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in(data, size);
  ScriptBus inner;
  sim::LockstepControllerBus bus(inner, 1000);
  Reference ref;
  bus.start();
  while (!in.empty()) {
    switch (in.u8() % 6u) {
      case 0: {  // a frame from the robot side (often SYNC/STEP_DONE-like ids)
        const hal::CanFrame f = read_frame(in);
        frame_properties(f, in.u32());
        inner.push(f, hal::RxStatus::kOk);
        break;
      }
      case 1:  // STEP_DONE for the expected cycle, or a nearby wrong one
        inner.push(sim::make_lockstep_frame(sim::kStepDoneId, ref.expected + (in.u8() % 3u) - 1u), hal::RxStatus::kOk);
        break;
      case 2:
        inner.push(hal::CanFrame{}, (in.u8() & 1u) ? hal::RxStatus::kIoError : hal::RxStatus::kLinkDown);
        break;
      case 3:
        ref.receive(inner, bus);
        break;
      case 4:
        ref.end_cycle(inner, bus);
        break;
      case 5:
        ref.now = static_cast<std::int64_t>(in.u32()) * 1000;
        bus.set_time_ns(ref.now);
        break;
    }
    FUZZ_CHECK(bus.status() == ref.status);
    FUZZ_CHECK(bus.cycle() == ref.cycle);
  }
  return 0;
}
