#include "learner/metrics_log.h"
#include "learner/line_files.h"
#include "learner/run_paths.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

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

double number_in(const std::string& text, const std::string& path) {
  try {
    return std::stod(text);
  } catch (const std::exception&) {
    throw std::runtime_error(path + " holds a line that is not a metrics row ('" + text.substr(0, 40) +
                             "'); move the file aside to resume");
  }
}

double field(const std::string& csv_line, size_t column, const std::string& path) {
  std::stringstream ss(csv_line);
  std::string cell;
  for (size_t c = 0; std::getline(ss, cell, ','); ++c) {
    if (c == column) return number_in(cell, path);
  }
  return number_in("", path);
}

// The version of a metrics.jsonl line ({"version": N, ...}).
double jsonl_version(const std::string& line, const std::string& path) {
  const auto row = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (!row.is_object() || !row.contains("version") || !row["version"].is_number()) {
    throw std::runtime_error(path + " holds a line that is not a metrics row ('" + line.substr(0, 40) +
                             "'); move the file aside to resume");
  }
  return row["version"].get<double>();
}

// A metric as metrics.jsonl holds it: integers as integers, others to 6
// significant digits (the CSV's), non-finite values as null.
nlohmann::ordered_json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  if (v == std::floor(v) && std::fabs(v) < 1e15) return static_cast<int64_t>(v);
  return std::stod(number(v));
}

}  // namespace

MetricsLog::MetricsLog(const std::string& run_dir, uint64_t resumed_version) {
  const RunPaths paths(run_dir);
  csv_path_ = paths.metrics_csv();
  const double last = static_cast<double>(resumed_version);
  if (std::filesystem::exists(csv_path_)) {
    const std::vector<std::string> lines = complete_lines(csv_path_);
    std::vector<std::string> kept;
    if (!lines.empty()) {
      std::stringstream ss(lines[0]);
      std::string col;
      while (std::getline(ss, col, ',')) columns_.push_back(col);
      const auto at = std::find(columns_.begin(), columns_.end(), "version");
      if (at == columns_.end()) throw std::runtime_error(csv_path_ + " has no version column; move it aside");
      kept.push_back(lines[0]);
      for (size_t i = 1; i < lines.size(); ++i) {
        if (field(lines[i], static_cast<size_t>(at - columns_.begin()), csv_path_) <= last) kept.push_back(lines[i]);
      }
      dropped_rows_ = lines.size() - kept.size();
    }
    rewrite_lines(csv_path_, kept);
  }
  const std::string jsonl_path = paths.metrics_jsonl();
  if (std::filesystem::exists(jsonl_path)) {
    std::vector<std::string> kept;
    for (const auto& l : complete_lines(jsonl_path)) {
      if (jsonl_version(l, jsonl_path) <= last) kept.push_back(l);
    }
    rewrite_lines(jsonl_path, kept);
  }
  csv_.open(csv_path_, std::ios::app);
  jsonl_.open(jsonl_path, std::ios::app);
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
  nlohmann::ordered_json line = nlohmann::ordered_json::object();
  for (const auto& [k, v] : row) line[k] = json_number(v);
  jsonl_ << line.dump() << "\n";
}

void MetricsLog::flush() {
  csv_.flush();
  jsonl_.flush();
}

}  // namespace irvic::learner
