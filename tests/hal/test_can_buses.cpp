// hal/can: loopback bus (ordering, overflow, timeouts, filters, faults), SPSC ring (incl. a
// two-thread stress run), MCU ring-buffer bus.
#include <CppUTest/TestHarness.h>

#include <atomic>
#include <thread>

#include "alloc_counter.h"
#include "hal/can/loopback_bus.h"
#include "hal/can/mcu_can_bus.h"
#include "hal/can/spsc_ring.h"
#include "hal/linux/socketcan_bus.h"

using namespace hqpctl::hal;

namespace {
CanFrame numbered(std::uint32_t id, std::uint8_t n) {
  const std::uint8_t bytes[3] = {n, static_cast<std::uint8_t>(n ^ 0xA5u), 0x42};
  return make_frame(id, bytes, 3);
}
}  // namespace

TEST_GROUP(LoopbackBus){};

TEST(LoopbackBus, DeliversInOrderToOthersButNotToSender) {
  LoopbackHub hub;
  LoopbackBus<16> a(hub), b(hub), c(hub);
  LONGS_EQUAL(3, hub.ports());
  for (std::uint8_t i = 0; i < 10; ++i) CHECK(a.send(numbered(0x100u + i, i)) == TxStatus::kOk);
  LONGS_EQUAL(0, a.pending());
  for (LoopbackPort* p : {static_cast<LoopbackPort*>(&b), static_cast<LoopbackPort*>(&c)}) {
    for (std::uint8_t i = 0; i < 10; ++i) {
      CanFrame f;
      CHECK(p->receive(f, 0) == RxStatus::kOk);
      LONGS_EQUAL(0x100u + i, f.id);
      LONGS_EQUAL(3, f.len);
      BYTES_EQUAL(i, f.data[0]);
      BYTES_EQUAL(i ^ 0xA5u, f.data[1]);
    }
    CanFrame f;
    CHECK(p->receive(f, 0) == RxStatus::kTimeout);
  }
  LONGS_EQUAL(10, a.counters().tx_frames);
  LONGS_EQUAL(10, b.counters().rx_frames);
}

TEST(LoopbackBus, OverflowDropsNewestAndCounts) {
  LoopbackHub hub;
  LoopbackBus<4> tx(hub), rx(hub);
  for (std::uint8_t i = 0; i < 7; ++i) CHECK(tx.send(numbered(0x10, i)) == TxStatus::kOk);
  LONGS_EQUAL(4, rx.pending());
  LONGS_EQUAL(3, rx.counters().rx_overflow);
  for (std::uint8_t i = 0; i < 4; ++i) {
    CanFrame f;
    CHECK(rx.receive(f, 0) == RxStatus::kOk);
    BYTES_EQUAL(i, f.data[0]);  // the oldest four survive, in order
  }
  // Wrap-around after overflow keeps order.
  for (std::uint8_t i = 10; i < 13; ++i) tx.send(numbered(0x10, i));
  for (std::uint8_t i = 10; i < 13; ++i) {
    CanFrame f;
    CHECK(rx.receive(f, 0) == RxStatus::kOk);
    BYTES_EQUAL(i, f.data[0]);
  }
}

TEST(LoopbackBus, TimeoutIsImmediateAndCounted) {
  LoopbackHub hub;
  LoopbackBus<2> rx(hub);
  CanFrame f;
  f.id = 0x7;
  CHECK(rx.receive(f, 0) == RxStatus::kTimeout);
  CHECK(rx.receive(f, 1000000) == RxStatus::kTimeout);  // 1 s asked: returns at once
  LONGS_EQUAL(2, rx.timeouts());
  LONGS_EQUAL(0x7, f.id);  // untouched
}

TEST(LoopbackBus, StampsWithHubClock) {
  LoopbackHub hub;
  LoopbackBus<2> tx(hub), rx(hub);
  hub.set_time_ns(5000);
  hub.advance_ns(250);
  tx.send(numbered(1, 1));
  CanFrame f;
  CHECK(rx.receive(f, 0) == RxStatus::kOk);
  LONGS_EQUAL(5250, f.timestamp_ns);
}

TEST(LoopbackBus, FiltersUseSocketCanSemantics) {
  LoopbackHub hub;
  LoopbackBus<8> tx(hub), rx(hub);
  const CanFilter filters[] = {{0x140, 0x7F0, false}, {0x1ABCDE00, 0x1FFFFF00, true}};
  rx.set_filters(CanFilterList{filters, 2});
  tx.send(numbered(0x141, 1));  // passes 0x14x
  tx.send(numbered(0x151, 2));  // rejected
  CanFrame ext = numbered(0x1ABCDE42, 3);
  ext.flags = CanFrame::kExtended;
  tx.send(ext);  // passes extended filter
  CanFrame std_same = numbered(0x142, 4);
  tx.send(std_same);  // passes
  CanFrame ext_low = numbered(0x141, 5);
  ext_low.flags = CanFrame::kExtended;
  tx.send(ext_low);  // extended 0x141: the standard filter must not match it
  LONGS_EQUAL(3, rx.pending());
  LONGS_EQUAL(2, rx.counters().rx_filtered);
}

TEST(LoopbackBus, RejectsInvalidFrames) {
  LoopbackHub hub;
  LoopbackBus<2> tx(hub), rx(hub);
  CanFrame f = numbered(0x800, 1);  // 12 bits in a standard id
  CHECK(tx.send(f) == TxStatus::kInvalidFrame);
  f.flags = CanFrame::kExtended;
  CHECK(tx.send(f) == TxStatus::kOk);
  f.id = 0x20000000;
  CHECK(tx.send(f) == TxStatus::kInvalidFrame);
  CanFrame g = numbered(0x10, 1);
  g.len = 9;
  CHECK(tx.send(g) == TxStatus::kInvalidFrame);
  g.len = 8;
  g.flags = CanFrame::kError;
  CHECK(tx.send(g) == TxStatus::kInvalidFrame);
  LONGS_EQUAL(4, tx.counters().tx_errors);
  LONGS_EQUAL(1, rx.pending());
}

TEST(LoopbackBus, InjectedFaultsAndRecovery) {
  LoopbackHub hub;
  LoopbackBus<4> tx(hub), rx(hub);
  hub.set_state(BusState::kBusOff);
  CHECK(tx.state() == BusState::kBusOff);
  CHECK(tx.send(numbered(1, 1)) == TxStatus::kBusOff);
  hub.set_state(BusState::kLinkDown);
  CHECK(tx.send(numbered(1, 1)) == TxStatus::kLinkDown);
  CanFrame f;
  CHECK(rx.receive(f, 0) == RxStatus::kLinkDown);
  hub.set_state(BusState::kErrorActive);
  hub.set_tx_full(true);
  CHECK(tx.send(numbered(1, 1)) == TxStatus::kTxFull);
  hub.set_tx_full(false);
  CHECK(tx.send(numbered(1, 2)) == TxStatus::kOk);
  CHECK(rx.receive(f, 0) == RxStatus::kOk);
  BYTES_EQUAL(2, f.data[0]);
  const BusCounters c = tx.counters();
  LONGS_EQUAL(1, c.bus_off_events);
  LONGS_EQUAL(1, c.link_down_events);
  LONGS_EQUAL(1, c.link_recoveries);
  LONGS_EQUAL(1, c.tx_full);
}

TEST(LoopbackBus, DetachOnDestructionAndNoHeap) {
  LoopbackHub hub;
  hqpctl::test::AllocationCounter counter;
  {
    LoopbackBus<8> a(hub);
    {
      LoopbackBus<8> b(hub);
      LONGS_EQUAL(2, hub.ports());
      for (std::uint8_t i = 0; i < 20; ++i) a.send(numbered(3, i));
    }
    LONGS_EQUAL(1, hub.ports());
    CHECK(a.send(numbered(3, 0)) == TxStatus::kOk);  // nobody listening: fine
  }
  LONGS_EQUAL(0, hub.ports());
  LONGS_EQUAL(0, counter.allocations());
}

TEST_GROUP(SpscRing){};

TEST(SpscRing, FullEmptyAndOrder) {
  SpscRing<int, 4> r;
  int v = -1;
  CHECK_FALSE(r.pop(v));
  for (int i = 0; i < 4; ++i) CHECK(r.push(i));
  CHECK_FALSE(r.push(99));
  LONGS_EQUAL(4, r.size());
  for (int round = 0; round < 1000; ++round) {  // many wraps of the slot index
    CHECK(r.pop(v));
    LONGS_EQUAL(round, v);
    CHECK(r.push(round + 4));
  }
}

TEST(SpscRing, TwoThreadsKeepEverySequenceNumberInOrder) {
  static SpscRing<std::uint32_t, 64> ring;  // static: the stress run is long-lived
  constexpr std::uint32_t kCount = 50000;
  std::atomic<bool> bad{false};
  std::thread consumer([&] {
    std::uint32_t expected = 0, v = 0;
    while (expected < kCount) {
      if (ring.pop(v)) {
        if (v != expected) bad = true;
        ++expected;
      } else {
        std::this_thread::yield();  // 2 shared cores: let the producer run
      }
    }
  });
  for (std::uint32_t i = 0; i < kCount;) {
    if (ring.push(i)) {
      ++i;
    } else {
      std::this_thread::yield();
    }
  }
  consumer.join();
  CHECK_FALSE(bad.load());
  CHECK(ring.empty());
}

TEST_GROUP(McuCanBus){};

namespace {
struct FakeClock {
  std::int64_t t = 0;
  int kicks = 0;
};
std::int64_t fake_now(void* ctx) {
  auto* c = static_cast<FakeClock*>(ctx);
  c->t += 100000;  // 100 us per read: a timed receive must end after a bounded number of reads
  return c->t;
}
void fake_kick(void* ctx) { ++static_cast<FakeClock*>(ctx)->kicks; }
}  // namespace

TEST(McuCanBus, IsrReceiveAndTransmitPaths) {
  McuCanBus<8, 4> bus;
  FakeClock clk;
  McuCanHooks hooks;
  hooks.kick_tx = fake_kick;
  hooks.now_ns = fake_now;
  hooks.ctx = &clk;
  bus.set_hooks(hooks);

  CHECK(bus.isr_on_receive(numbered(0x21, 7)));
  CanFrame f;
  CHECK(bus.receive(f, 0) == RxStatus::kOk);
  LONGS_EQUAL(0x21, f.id);
  CHECK(f.timestamp_ns > 0);

  for (std::uint8_t i = 0; i < 4; ++i) CHECK(bus.send(numbered(0x30, i)) == TxStatus::kOk);
  CHECK(bus.send(numbered(0x30, 9)) == TxStatus::kTxFull);
  LONGS_EQUAL(4, clk.kicks);
  for (std::uint8_t i = 0; i < 4; ++i) {
    CHECK(bus.isr_next_tx(f));
    BYTES_EQUAL(i, f.data[0]);
  }
  CHECK_FALSE(bus.isr_next_tx(f));
  LONGS_EQUAL(1, bus.counters().tx_full);
}

TEST(McuCanBus, RxOverflowCountedAndTimeoutBounded) {
  McuCanBus<2, 2> bus;
  CHECK(bus.isr_on_receive(numbered(1, 0)));
  CHECK(bus.isr_on_receive(numbered(1, 1)));
  CHECK_FALSE(bus.isr_on_receive(numbered(1, 2)));
  LONGS_EQUAL(1, bus.counters().rx_overflow);
  CanFrame f;
  CHECK(bus.receive(f, 0) == RxStatus::kOk);
  CHECK(bus.receive(f, 0) == RxStatus::kOk);
  CHECK(bus.receive(f, 5000) == RxStatus::kTimeout);  // no clock: one poll
  FakeClock clk;
  McuCanHooks hooks;
  hooks.now_ns = fake_now;
  hooks.ctx = &clk;
  bus.set_hooks(hooks);
  CHECK(bus.receive(f, 1000) == RxStatus::kTimeout);  // 1 ms on a clock that moves 100 us per read
  CHECK(clk.t <= 1300000);
}

TEST(McuCanBus, ErrorStateFromIsr) {
  McuCanBus<2, 2> bus;
  bus.isr_set_state(BusState::kErrorPassive);
  CHECK(bus.send(numbered(1, 0)) == TxStatus::kOk);
  bus.isr_set_state(BusState::kBusOff);
  CHECK(bus.send(numbered(1, 0)) == TxStatus::kBusOff);
  bus.isr_set_state(BusState::kErrorActive);
  CanFrame err = numbered(0, 0);
  err.flags = CanFrame::kError;
  CHECK(bus.isr_on_receive(err));
  CanFrame f;
  CHECK(bus.receive(f, 0) == RxStatus::kTimeout);  // error frames are counted, never delivered
  const BusCounters c = bus.counters();
  LONGS_EQUAL(1, c.bus_off_events);
  LONGS_EQUAL(1, c.link_recoveries);
  LONGS_EQUAL(1, c.error_frames);
}

TEST_GROUP(SocketCanBusWithoutCan){};

// Runs on any host: a kernel without CAN (containers, many CI runners) gives kNoCanSupport, one with CAN
// gives kNoSuchInterface for a name that does not exist. Either way: a status, and an unopened
// bus answers kLinkDown (after one cheap link probe), never a crash or a block.
TEST(SocketCanBusWithoutCan, OpenFailureAndClosedBusAreStatuses) {
  SocketCanBus bus;
  const SocketCanOpenStatus s = bus.open("hqpnosuchif0");
  CHECK(s == SocketCanOpenStatus::kNoCanSupport || s == SocketCanOpenStatus::kNoSuchInterface);
  CHECK_FALSE(bus.is_open());
  CHECK(bus.state() == BusState::kLinkDown);
  const std::uint8_t b[1] = {1};
  CHECK(bus.send(make_frame(0x10, b, 1)) == TxStatus::kLinkDown);
  CanFrame f;
  CHECK(bus.receive(f, 1000) == RxStatus::kLinkDown);
  CHECK(bus.open("an-interface-name-too-long") == SocketCanOpenStatus::kBadArgument);
  CanFilter many[SocketCanOptions::kMaxFilters + 1];
  SocketCanOptions opt;
  opt.filters = CanFilterList{many, SocketCanOptions::kMaxFilters + 1};
  CHECK(bus.open("vcan0", opt) == SocketCanOpenStatus::kBadArgument);
}
