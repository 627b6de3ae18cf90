// Host side of the processor-in-the-loop link (host_sim/sim/pil.h): the SLCAN stream bus against
// hand-written SLCAN lines (hal/can/slcan.h's format), and QemuController's error paths with
// stand-in programs: a missing image, a program that exits at once, one that never connects its
// UART (killed and reaped after the start timeout: no orphan). The closed loop with the real
// image is a ctest of the cross builds (fw_control_pil_*).
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "CppUTest/TestHarness.h"
#include "host_sim/sim/lockstep.h"
#include "host_sim/sim/pil.h"

using namespace hqpctl;
using namespace hqpctl::sim;

TEST_GROUP(PilLink) {
  int fds[2] = {-1, -1};
  void setup() override { CHECK_EQUAL(0, socketpair(AF_UNIX, SOCK_STREAM, 0, fds)); }
  void teardown() override {
    close(fds[0]);
    close(fds[1]);
  }
  std::string read_some() {
    char buf[256];
    const ssize_t n = recv(fds[1], buf, sizeof(buf), 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }
};

TEST(PilLink, SendWritesTheSlcanLineOfTheFrame) {
  SlcanStreamBus bus(fds[0]);
  // SYNC(5): id 0x080, 4 bytes, little-endian cycle number.
  CHECK(bus.send(make_lockstep_frame(kSyncId, 5)) == hal::TxStatus::kOk);
  STRCMP_EQUAL("t080405000000\r", read_some().c_str());
  hal::CanFrame f;
  f.id = 0x1ABCDEF0;
  f.flags = hal::CanFrame::kExtended;
  f.len = 2;
  f.data[0] = 0x01;
  f.data[1] = 0xFE;
  CHECK(bus.send(f) == hal::TxStatus::kOk);
  STRCMP_EQUAL("T1ABCDEF0201FE\r", read_some().c_str());
  CHECK(bus.send_command("C"));
  STRCMP_EQUAL("C\r", read_some().c_str());
}

TEST(PilLink, ReceiveDecodesLinesSplitAnywhereAndSkipsCommandAnswers) {
  SlcanStreamBus bus(fds[0]);
  const char* a = "\rt08140700";  // a CR (an adapter's "done"), then STEP_DONE(7) in two pieces
  const char* b = "0000\rt0013010203\r\a";
  CHECK(send(fds[1], a, std::strlen(a), 0) > 0);
  CHECK(send(fds[1], b, std::strlen(b), 0) > 0);
  hal::CanFrame f;
  CHECK(bus.receive(f, 100000) == hal::RxStatus::kOk);
  std::uint32_t k = 0;
  CHECK(is_lockstep_frame(f, kStepDoneId, &k));
  LONGS_EQUAL(7, k);
  CHECK(bus.receive(f, 100000) == hal::RxStatus::kOk);
  LONGS_EQUAL(0x001, f.id);
  LONGS_EQUAL(3, f.len);
  LONGS_EQUAL(0x01, f.data[0]);
  LONGS_EQUAL(0x02, f.data[1]);
  LONGS_EQUAL(0x03, f.data[2]);
}

TEST(PilLink, SilenceIsATimeoutAndAClosedPeerIsLinkDown) {
  SlcanStreamBus bus(fds[0]);
  hal::CanFrame f;
  CHECK(bus.receive(f, 20000) == hal::RxStatus::kTimeout);
  const char* bad = "t0012zz\r";  // bad hex: counted, no frame
  CHECK(send(fds[1], bad, std::strlen(bad), 0) > 0);
  shutdown(fds[1], SHUT_WR);
  CHECK(bus.receive(f, 100000) == hal::RxStatus::kLinkDown);
  LONGS_EQUAL(1, bus.decode_errors());
}

TEST_GROUP(PilQemu){std::string script(const char* name, const char* body){
    const std::string path = std::string(HQPCTL_TEST_TMP) + "/" + name;
std::FILE* f = std::fopen(path.c_str(), "w");
CHECK(f != nullptr);
std::fputs(body, f);
std::fclose(f);
chmod(path.c_str(), 0755);
return path;
}
PilOptions options(const std::string& qemu) {
  PilOptions o;
  CHECK(find_pil_target("qemu-m7", &o.target));
  o.image = script("fake_image.elf", "not an image\n");
  o.qemu = qemu;
  o.start_timeout_ms = 300;
  return o;
}
}
;

TEST(PilQemu, TargetsAreTheTwoCores) {
  PilTarget t;
  CHECK(find_pil_target("qemu-m4f", &t));
  STRCMP_EQUAL("mps2-an386", t.machine.c_str());
  CHECK(find_pil_target("qemu-m7", &t));
  STRCMP_EQUAL("mps2-an500", t.machine.c_str());
  CHECK_FALSE(find_pil_target("qemu", &t));
}

TEST(PilQemu, MissingImageIsAnError) {
  PilOptions o = options("/bin/true");
  o.image = "/nonexistent/fw_control.elf";
  QemuController q;
  std::string err;
  CHECK_FALSE(q.start(o, &err));
  CHECK(err.find("no image") != std::string::npos);
}

TEST(PilQemu, AnEmulatorThatExitsAtOnceIsAnErrorWithItsOutput) {
  QemuController q;
  std::string err;
  CHECK_FALSE(q.start(options(script("exits.sh", "#!/bin/sh\necho no such machine >&2\nexit 1\n")), &err));
  CHECK(err.find("exited before connecting") != std::string::npos);
  CHECK(err.find("no such machine") != std::string::npos);
}

TEST(PilQemu, AnEmulatorThatNeverConnectsIsKilledAndReaped) {
  QemuController q;
  std::string err;
  CHECK_FALSE(q.start(options(script("silent.sh", "#!/bin/sh\nexec sleep 30\n")), &err));
  CHECK(err.find("did not connect") != std::string::npos);
  LONGS_EQUAL(-1, q.pid());  // reaped
}
