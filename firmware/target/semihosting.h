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
  fault = 1,      // HardFault/MemManage/BusFault/UsageFault/NMI: see fault.cpp
  heap_used = 3,  // malloc/calloc/realloc/_sbrk called: the target has no heap
  first_image_code = 16,
};

// Writes a NUL-terminated string to the host console (SYS_WRITE0).
void semihost_write(const char* text);

// Ends the program with `code` as the emulator's exit status (SYS_EXIT_EXTENDED with
// ADP_Stopped_ApplicationExit). Does not run destructors or atexit handlers.
[[noreturn]] void semihost_exit(int code);

// Host files (SYS_OPEN, SYS_READ, SYS_WRITE, SYS_CLOSE, SYS_FLEN): the images that replay
// recorded data read it from the host's file system (no data set is linked into the image) and
// write their per-step measurements there. semihost_open opens for reading, semihost_create
// creates or truncates for writing (binary mode); both return a handle >= 0, or -1.
// semihost_read returns the bytes read (0 at the end of the file), -1 on error;
// semihost_write_file true when every byte was written.
int semihost_open(const char* path);
int semihost_create(const char* path);
long semihost_read(int handle, void* buffer, unsigned long bytes);
bool semihost_write_file(int handle, const void* data, unsigned long bytes);
void semihost_close(int handle);
long semihost_file_length(int handle);

// The command line the emulator passes to the image (SYS_GET_CMDLINE; QEMU: the image's path,
// a space, then what -append gave). Writes a NUL-terminated string of at most capacity - 1
// characters; false when it does not fit.
bool semihost_command_line(char* buffer, unsigned long capacity);

// Ends the program as an error (SYS_EXIT with ADP_Stopped_InternalError): QEMU exits with 1.
// Used where nothing else may be trusted any more (fault handlers).
[[noreturn]] void semihost_abort();

}  // namespace hqpctl::firmware
