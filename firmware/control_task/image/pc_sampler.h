#pragma once
// Development tool of the fw_control image: a statistical profile of the program counter.
// CMSDK timer 1 interrupts every `period_ticks` clocks (under -icount a fixed number of
// instructions) and writes the interrupted PC to a host file (4 bytes little-endian per sample,
// semihosting). firmware/control_task/tools/pc_profile.sh maps the PCs to functions with the
// image's symbol table. Option pcprof=PATH (and pcprof_ticks=N). Target only.
#include <cstdint>

namespace hqpctl::firmware::image {

bool start_pc_sampler(const char* path, std::uint32_t period_ticks);
void stop_pc_sampler();

}  // namespace hqpctl::firmware::image
