// Output captured by the host stand-in of semihost_write (fake_semihosting.cpp).
#pragma once

#include <string>

namespace hqpctl::test {
// Returns everything written since the last call and clears it.
std::string take_console_output();
}  // namespace hqpctl::test
