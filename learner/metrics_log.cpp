#include "learner/metrics_log.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace irvic::learner {
namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  if (v == std::floor(v) && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%.6g", v);
  }
  return buf;
}

}  // namespace

MetricsLog::MetricsLog(const std::string& run_dir) {
  csv_path_ = run_dir + "/metrics.csv";
  const bool existed = std::filesystem::exists(csv_path_);
  if (existed) {
    std::ifstream in(csv_path_);
    std::string header;
    std::getline(in, header);
    std::stringstream ss(header);
    std::string col;
    while (std::getline(ss, col, ',')) columns_.push_back(col);
  }
  csv_.open(csv_path_, std::ios::app);
  jsonl_.open(run_dir + "/metrics.jsonl", std::ios::app);
  if (!csv_ || !jsonl_) throw std::runtime_error("cannot write metrics in " + run_dir);
}

void MetricsLog::append(const MetricRow& row) {
  if (columns_.empty()) {
    for (size_t i = 0; i < row.size(); ++i) {
      columns_.push_back(row[i].first);
      csv_ << (i ? "," : "") << row[i].first;
    }
    csv_ << "\n";
  }
  for (size_t c = 0; c < columns_.size(); ++c) {
    std::string value;
    for (const auto& [k, v] : row) {
      if (k == columns_[c]) {
        value = std::isfinite(v) ? number(v) : "";
        break;
      }
    }
    csv_ << (c ? "," : "") << value;
  }
  csv_ << "\n";
  jsonl_ << "{";
  for (size_t i = 0; i < row.size(); ++i) jsonl_ << (i ? ", " : "") << "\"" << row[i].first << "\": " << number(row[i].second);
  jsonl_ << "}\n";
}

void MetricsLog::flush() {
  csv_.flush();
  jsonl_.flush();
}

}  // namespace irvic::learner
