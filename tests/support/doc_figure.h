#pragma once
// A figure quoted by a design note, read back by a test so that the note cannot drift from the
// code: doc_figure("core/wbc/README.md", "`sizeof(WbcController<double>)` =") returns the number
// written after that key (digits, thousands commas, one decimal point), or -1 when the key or
// the number is missing. Host tests only (reads the source tree at HQPCTL_SOURCE_DIR).
#include <fstream>
#include <sstream>
#include <string>

namespace hqpctl::test {

inline double doc_figure(const char* relative_path, const char* key) {
  std::ifstream in(std::string(HQPCTL_SOURCE_DIR) + "/" + relative_path);
  if (!in) return -1.0;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::string::size_type at = text.find(key);
  if (at == std::string::npos) return -1.0;
  std::string::size_type i = at + std::string(key).size();
  while (i < text.size() && text[i] == ' ') ++i;
  std::string digits;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') {
      digits += c;
    } else if (c == '.' && i + 1 < text.size() && text[i + 1] >= '0' && text[i + 1] <= '9') {
      digits += c;
    } else if (c != ',' || digits.empty()) {
      break;
    }
  }
  return digits.empty() ? -1.0 : std::stod(digits);
}

}  // namespace hqpctl::test
