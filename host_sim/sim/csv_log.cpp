#include "host_sim/sim/csv_log.h"

#include <cinttypes>

namespace hqpctl::sim {

CsvLog::~CsvLog() { close(); }

bool CsvLog::open(const std::string& path, const std::vector<std::string>& columns) {
  close();
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) return false;
  ncols_ = columns.size();
  std::string h;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) h += ',';
    h += columns[i];
  }
  h += '\n';
  return std::fputs(h.c_str(), f_) >= 0;
}

void CsvLog::add(double v) {
  char buf[32];
  // 10 significant digits: well below the solver and sensor noise, and a stable byte pattern.
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  if (in_row_++) row_ += ',';
  row_ += buf;
}

void CsvLog::add_int(long long v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%lld", v);
  if (in_row_++) row_ += ',';
  row_ += buf;
}

bool CsvLog::end_row() {
  bool ok = f_ != nullptr && in_row_ == ncols_;
  row_ += '\n';
  if (f_) ok = std::fputs(row_.c_str(), f_) >= 0 && ok;
  row_.clear();
  in_row_ = 0;
  return ok;
}

void CsvLog::close() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
}

}  // namespace hqpctl::sim
