#include "firmware/control_task/image/image_args.h"

#include <cstring>

namespace hqpctl::firmware::image {
namespace {

bool parse_u64(const char* s, std::size_t n, std::uint64_t* v) {
  if (n == 0 || n > 19) return false;
  std::uint64_t r = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    r = r * 10u + static_cast<std::uint64_t>(s[i] - '0');
  }
  *v = r;
  return true;
}

bool parse_u32(const char* s, std::size_t n, std::uint32_t* v) {
  std::uint64_t r = 0;
  if (!parse_u64(s, n, &r) || r > 0xFFFFFFFFu) return false;
  *v = static_cast<std::uint32_t>(r);
  return true;
}

bool parse_u16(const char* s, std::size_t n, std::uint16_t* v) {
  std::uint64_t r = 0;
  if (!parse_u64(s, n, &r) || r > 0xFFFFu) return false;
  *v = static_cast<std::uint16_t>(r);
  return true;
}

bool copy_path(const char* s, std::size_t n, char (&out)[kPathChars]) {
  if (n == 0 || n >= kPathChars) return false;
  std::memcpy(out, s, n);
  out[n] = '\0';
  return true;
}

bool is(const char* key, std::size_t n, const char* name) {
  return std::strlen(name) == n && std::memcmp(key, name, n) == 0;
}

// One key=value option.
bool parse_option(const char* key, std::size_t nk, const char* v, std::size_t nv, ImageArgs* a) {
  replay::CommandTolerance& t = a->tolerance;
  if (is(key, nk, "mode")) {
    if (nv == 4 && std::memcmp(v, "held", 4) == 0)
      a->mode = RunMode::kHeld;
    else if (nv == 6 && std::memcmp(v, "replay", 6) == 0)
      a->mode = RunMode::kReplay;
    else if (nv == 3 && std::memcmp(v, "pil", 3) == 0)
      a->mode = RunMode::kPil;
    else
      return false;
    return true;
  }
  if (is(key, nk, "file")) return copy_path(v, nv, a->file);
  if (is(key, nk, "profile")) return copy_path(v, nv, a->profile);
  if (is(key, nk, "steps")) return parse_u32(v, nv, &a->steps);
  if (is(key, nk, "period_us")) return parse_u32(v, nv, &a->period_us) && a->period_us >= 10 && a->period_us <= 100000;
  if (is(key, nk, "tick_instructions")) return parse_u32(v, nv, &a->tick_instructions) && a->tick_instructions >= 1000;
  if (is(key, nk, "budget")) return parse_u64(v, nv, &a->budget);
  if (is(key, nk, "slow")) return parse_u32(v, nv, &a->slow);
  if (is(key, nk, "slow_from")) return parse_u32(v, nv, &a->slow_from);
  if (is(key, nk, "expect_overrun_stop")) {
    std::uint32_t b = 0;
    if (!parse_u32(v, nv, &b) || b > 1) return false;
    a->expect_overrun_stop = b == 1;
    return true;
  }
  if (is(key, nk, "pcprof")) return copy_path(v, nv, a->pcprof);
  if (is(key, nk, "wfi")) {
    std::uint32_t b = 0;
    if (!parse_u32(v, nv, &b) || b > 1) return false;
    a->pil_wfi = b == 1;
    return true;
  }
  if (is(key, nk, "pcprof_ticks")) return parse_u32(v, nv, &a->pcprof_ticks) && a->pcprof_ticks >= 2;
  if (is(key, nk, "allow_beyond")) return parse_u32(v, nv, &a->allow_beyond);
  if (is(key, nk, "tol_p")) return parse_u16(v, nv, &t.p);
  if (is(key, nk, "tol_v")) return parse_u16(v, nv, &t.v);
  if (is(key, nk, "tol_kp")) return parse_u16(v, nv, &t.kp);
  if (is(key, nk, "tol_kd")) return parse_u16(v, nv, &t.kd);
  if (is(key, nk, "tol_t")) return parse_u16(v, nv, &t.t);
  return false;
}

}  // namespace

bool parse_args(const char* line, ImageArgs* a, const char** error) {
  *a = ImageArgs{};
  *error = nullptr;
  std::size_t i = 0;
  bool first = true;
  while (line[i] != '\0') {
    while (line[i] == ' ') ++i;
    const std::size_t start = i;
    while (line[i] != '\0' && line[i] != ' ') ++i;
    const std::size_t n = i - start;
    if (n == 0) break;
    const char* tok = line + start;
    const char* eq = static_cast<const char*>(std::memchr(tok, '=', n));
    if (eq == nullptr) {
      if (first) {  // the image's own path (QEMU puts it first)
        first = false;
        continue;
      }
      *error = tok;
      return false;
    }
    first = false;
    const std::size_t nk = static_cast<std::size_t>(eq - tok);
    if (!parse_option(tok, nk, eq + 1, n - nk - 1, a)) {
      *error = tok;
      return false;
    }
  }
  if (a->mode == RunMode::kReplay && a->file[0] == '\0') {
    *error = "mode=replay needs file=PATH";
    return false;
  }
  return true;
}

}  // namespace hqpctl::firmware::image
