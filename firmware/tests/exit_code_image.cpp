// main's return value must become QEMU's exit status (newlib exit -> SYS_EXIT_EXTENDED):
// the smoke images rely on it to report their verdict.
#include "firmware/target/console.h"

int main() {
  {
    hqpctl::firmware::Console out;
    out.text("exit with 42").newline();
  }
  return 42;
}
