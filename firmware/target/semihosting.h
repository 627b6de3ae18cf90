// Arm semihosting calls used by the firmware images: console output and exit with a code.
// Under QEMU (-semihosting-config enable=on,target=native) the debugger side is QEMU itself,
// so the exit code of an image becomes the exit status of qemu-system-arm, which ctest checks.
// On hardware without a debugger attached a semihosting call would halt: images that run on
// real boards must not call these (the control loop reports over CAN instead).
#pragma once

#include <cstdint>

namespace hqpctl::firmware {

// Exit codes of the target runtime. Images return 0 for success and their own codes from
// `first_image_code` upwards (documented per image), so a runtime failure is never mistaken
// for an image's verdict.
enum class ExitCode : int {
  success = 0,
  fault = 1,             // HardFault/MemManage/BusFault/UsageFault/NMI: see fault.cpp
  heap_used = 3,         // malloc/calloc/realloc/_sbrk called: the target has no heap
  first_image_code = 16,
};

// Writes a NUL-terminated string to the host console (SYS_WRITE0).
void semihost_write(const char* text);

// Ends the program with `code` as the emulator's exit status (SYS_EXIT_EXTENDED with
// ADP_Stopped_ApplicationExit). Does not run destructors or atexit handlers.
[[noreturn]] void semihost_exit(int code);

// Ends the program as an error (SYS_EXIT with ADP_Stopped_InternalError): QEMU exits with 1.
// Used where nothing else may be trusted any more (fault handlers).
[[noreturn]] void semihost_abort();

}  // namespace hqpctl::firmware
