// Host stand-in for the semihosting console calls: collects what Console writes, so the
// formatter (firmware/target/console.cpp) can be tested on the host.
#include <string>

#include "firmware/target/semihosting.h"
#include "fake_semihosting.h"

namespace {
std::string& captured() {
  static std::string text;
  return text;
}
}  // namespace

namespace hqpctl::firmware {
void semihost_write(const char* text) { captured() += text; }
}  // namespace hqpctl::firmware

namespace hqpctl::test {
std::string take_console_output() {
  std::string out;
  out.swap(captured());
  return out;
}
}  // namespace hqpctl::test
