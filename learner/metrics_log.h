#pragma once
// One row per update in <run dir>/metrics.csv and metrics.jsonl. The columns
// are fixed by the first row; a resumed run appends to the same files.
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace irvic::learner {

using MetricRow = std::vector<std::pair<std::string, double>>;

class MetricsLog {
 public:
  explicit MetricsLog(const std::string& run_dir);
  void append(const MetricRow& row);
  void flush();

 private:
  std::string csv_path_;
  std::ofstream csv_;
  std::ofstream jsonl_;
  std::vector<std::string> columns_;
};

}  // namespace irvic::learner
