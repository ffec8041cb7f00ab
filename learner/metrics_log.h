#pragma once
// One row per update in <run dir>/metrics.csv and metrics.jsonl. The columns
// are fixed by the first row. A resumed run appends to the same files after
// cutting them back to the checkpoint it resumed from: the rows of versions
// after it (their work is redone) and a partial last line go, so that every
// version appears once.
#include <cstdint>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace irvic::learner {

using MetricRow = std::vector<std::pair<std::string, double>>;

class MetricsLog {
 public:
  // resumed_version: the version the learner resumed from (0 for a new run).
  MetricsLog(const std::string& run_dir, uint64_t resumed_version);
  // Rows of metrics.csv cut because they came after resumed_version.
  size_t dropped_rows() const { return dropped_rows_; }
  void append(const MetricRow& row);
  void flush();

 private:
  std::string csv_path_;
  std::ofstream csv_;
  std::ofstream jsonl_;
  std::vector<std::string> columns_;
  size_t dropped_rows_ = 0;
};

}  // namespace irvic::learner
