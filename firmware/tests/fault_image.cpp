// Executes a permanently undefined instruction: UsageFault, escalated to HardFault (the
// configurable faults are not enabled), must end QEMU with exit code 1 and a report.
#include "firmware/target/console.h"

int main() {
  {
    hqpctl::firmware::Console out;
    out.text("fault image: executing udf").newline();
  }
  __asm__ volatile("udf #0");
  return 0;  // not reached: a 0 here would make the test fail
}
