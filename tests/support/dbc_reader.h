#pragma once
// A small, generic DBC reader for tests (host only): messages, signals (Motorola/Intel bit
// numbering, factor, offset, simple multiplexing) and integer message attributes (BA_ ... BO_),
// from the DBC format itself, not from any codec's layout, so a DBC file can be checked against
// the code that produces the frames. Include before CppUTest's headers (its leak detector
// redefines `new`).
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "hal/can/can_frame.h"

namespace hqpctl::test {

struct DbcSignal {
  int start = 0, length = 0;
  bool motorola = true, is_signed = false;
  double factor = 1, offset = 0;
  bool multiplexer = false;  // "M": its value selects the multiplexed signals
  int mux_value = -1;        // "mN": present only when the multiplexer is N; -1 = always present
};

struct DbcMessage {
  std::map<std::string, DbcSignal> signals;
  std::map<std::string, long> attributes;  // BA_ "name" BO_ id value;
};

using Dbc = std::map<std::uint32_t, DbcMessage>;

inline Dbc load_dbc(const char* path) {
  Dbc db;
  std::ifstream in(path);
  std::string line;
  std::uint32_t current = 0xFFFFFFFFu;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "BO_") {
      s >> current;
      db[current];
    } else if (tag == "SG_" && current != 0xFFFFFFFFu) {
      // SG_ name [M|mN] : start|len@order sign (factor,offset) [min|max] "unit" receivers
      std::string name, token, layout, scale;
      s >> name >> token;
      DbcSignal g;
      if (token != ":") {
        if (token == "M") {
          g.multiplexer = true;
        } else if (token.size() > 1 && token[0] == 'm') {
          g.mux_value = std::stoi(token.substr(1));
        }
        s >> token;  // ":"
      }
      s >> layout >> scale;
      char bar, at;
      std::istringstream l(layout);
      l >> g.start >> bar >> g.length >> at;
      const char order = static_cast<char>(l.get());
      const char sign = static_cast<char>(l.get());
      g.motorola = order == '0';
      g.is_signed = sign == '-';
      std::sscanf(scale.c_str(), "(%lf,%lf)", &g.factor, &g.offset);
      db[current].signals[name] = g;
    } else if (tag == "BA_") {
      // BA_ "name" BO_ id value;
      std::string name, object;
      std::uint32_t id = 0;
      long value = 0;
      s >> name >> object;
      if (object != "BO_") continue;
      s >> id >> value;
      if (name.size() >= 2) name = name.substr(1, name.size() - 2);
      db[id].attributes[name] = value;
    }
  }
  return db;
}

/// Raw bits of a signal, then factor and offset.
inline double dbc_decode(const DbcSignal& g, const hal::CanFrame& f) {
  std::uint64_t raw = 0;
  if (g.motorola) {
    int pos = g.start;  // MSB first; DBC "sawtooth" numbering
    for (int i = 0; i < g.length; ++i) {
      raw = (raw << 1) | ((f.data[pos / 8] >> (pos % 8)) & 1u);
      pos = (pos % 8 == 0) ? pos + 15 : pos - 1;
    }
  } else {
    for (int i = 0; i < g.length; ++i) {
      const int pos = g.start + i;
      raw |= static_cast<std::uint64_t>((f.data[pos / 8] >> (pos % 8)) & 1u) << i;
    }
  }
  double v = static_cast<double>(raw);
  if (g.is_signed && (raw >> (g.length - 1)) != 0) v -= static_cast<double>(1ull << g.length);
  return v * g.factor + g.offset;
}

/// The signals a DBC tool shows for this frame: every non-multiplexed one, and the multiplexed
/// ones whose value matches the multiplexer's.
inline std::map<std::string, DbcSignal> dbc_present_signals(const DbcMessage& m, const hal::CanFrame& f) {
  long mux = -1;
  for (const auto& kv : m.signals) {
    if (kv.second.multiplexer) mux = static_cast<long>(dbc_decode(kv.second, f));
  }
  std::map<std::string, DbcSignal> out;
  for (const auto& kv : m.signals) {
    if (kv.second.mux_value < 0 || kv.second.mux_value == mux) out[kv.first] = kv.second;
  }
  return out;
}

}  // namespace hqpctl::test
