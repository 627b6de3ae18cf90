#pragma once
// A CSV log with a header line, one row per control cycle. Host only. Numbers are printed with
// a fixed format, so the same run gives the same bytes.
#include <cstdio>
#include <string>
#include <vector>

namespace hqpctl::sim {

class CsvLog {
 public:
  CsvLog() = default;
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  bool open(const std::string& path, const std::vector<std::string>& columns);
  // Values of one row, in column order; the row is written by end_row().
  void add(double v);
  void add_int(long long v);
  bool end_row();
  void close();
  bool is_open() const { return f_ != nullptr; }
  std::size_t columns() const { return ncols_; }

 private:
  std::FILE* f_ = nullptr;
  std::size_t ncols_ = 0;
  std::size_t in_row_ = 0;
  std::string row_;
};

}  // namespace hqpctl::sim
