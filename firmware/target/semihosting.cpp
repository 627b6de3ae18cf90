#include "firmware/target/semihosting.h"

#include <cstddef>

namespace hqpctl::firmware {
namespace {

// Operation numbers and reason codes from Arm's "Semihosting for AArch32 and AArch64".
constexpr std::uint32_t kSysOpen = 0x01;
constexpr std::uint32_t kSysClose = 0x02;
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysWrite = 0x05;
constexpr std::uint32_t kSysRead = 0x06;
constexpr std::uint32_t kSysFlen = 0x0C;
constexpr std::uint32_t kSysGetCmdline = 0x15;
constexpr std::uint32_t kOpenModeReadBinary = 1;   // "rb" in the specification's mode table
constexpr std::uint32_t kOpenModeWriteBinary = 5;  // "wb"
constexpr std::uint32_t kSysExit = 0x18;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;
constexpr std::uint32_t kAdpStoppedInternalError = 0x20023;

// On M-profile the semihosting trap is BKPT 0xAB; r0 = operation, r1 = argument.
std::uint32_t semihost_call(std::uint32_t operation, const void* argument) {
  register std::uint32_t r0 __asm__("r0") = operation;
  register const void* r1 __asm__("r1") = argument;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

std::size_t length_of(const char* s) {
  std::size_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}

int open_file(const char* path, std::uint32_t mode) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(path)), mode,
                                  static_cast<std::uint32_t>(length_of(path))};
  return static_cast<int>(semihost_call(kSysOpen, block));
}

}  // namespace

void semihost_write(const char* text) { semihost_call(kSysWrite0, text); }

int semihost_open(const char* path) { return open_file(path, kOpenModeReadBinary); }
int semihost_create(const char* path) { return open_file(path, kOpenModeWriteBinary); }

bool semihost_write_file(int handle, const void* data, unsigned long bytes) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle),
                                  static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(data)),
                                  static_cast<std::uint32_t>(bytes)};
  return semihost_call(kSysWrite, block) == 0u;  // bytes NOT written
}

long semihost_read(int handle, void* buffer, unsigned long bytes) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle),
                                  static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(buffer)),
                                  static_cast<std::uint32_t>(bytes)};
  // SYS_READ returns the number of bytes NOT read (0 = all of them).
  const std::uint32_t left = semihost_call(kSysRead, block);
  if (left > bytes) return -1;
  return static_cast<long>(bytes - left);
}

void semihost_close(int handle) {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  semihost_call(kSysClose, block);
}

long semihost_file_length(int handle) {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  return static_cast<long>(static_cast<std::int32_t>(semihost_call(kSysFlen, block)));
}

bool semihost_command_line(char* buffer, unsigned long capacity) {
  if (capacity < 2) return false;
  std::uint32_t block[2] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(buffer)),
                            static_cast<std::uint32_t>(capacity)};
  // r0 = 0 on success; block[1] then holds the length.
  if (semihost_call(kSysGetCmdline, block) != 0u || block[1] >= capacity) return false;
  buffer[block[1]] = '\0';
  return true;
}

void semihost_exit(int code) {
  // SYS_EXIT_EXTENDED takes a parameter block {reason, subcode}; QEMU returns the subcode
  // as its exit status. The plain A32/T32 SYS_EXIT cannot carry a code (only 0 or 1).
  static std::uint32_t block[2];
  block[0] = kAdpStoppedApplicationExit;
  block[1] = static_cast<std::uint32_t>(code);
  semihost_call(kSysExitExtended, block);
  // Not reached under a semihosting host; on anything else, stop here visibly.
  for (;;) {
    __asm__ volatile("bkpt 0x00");
  }
}

void semihost_abort() {
  // For SYS_EXIT on AArch32 the reason code is passed directly in r1, not through a block.
  semihost_call(kSysExit, reinterpret_cast<const void*>(kAdpStoppedInternalError));
  for (;;) {
    __asm__ volatile("bkpt 0x00");
  }
}

}  // namespace hqpctl::firmware
