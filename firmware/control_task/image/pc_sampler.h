#pragma once
// Development tool of the fw_control image: a statistical profile of the program counter.
// CMSDK timer 1 interrupts every `period_ticks` clocks (under -icount a fixed number of
// instructions) and writes the interrupted PC and LR to a host file (two little-endian 32-bit words
// per sample, semihosting). firmware/control_task/tools/pc_profile.py maps the PCs to functions with the
// image's symbol table. Option pcprof=PATH (and pcprof_ticks=N). Target only.
#include <cstdint>

namespace hqpctl::firmware::image {

bool start_pc_sampler(const char* path, std::uint32_t period_ticks);
void stop_pc_sampler();

}  // namespace hqpctl::firmware::image
