#include "learner/live/metrics_history.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

namespace irvic::learner::live {

MetricsHistory::MetricsHistory(std::string jsonl_path) : path_(std::move(jsonl_path)) {}

void MetricsHistory::refresh() {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return;
  std::lock_guard<std::mutex> lock(mu_);
  const auto id = static_cast<uint64_t>(st.st_ino);
  const auto size = static_cast<uint64_t>(st.st_size);
  if (id != file_id_ || size < offset_) {  // a new or rewritten file: read it from its start
    file_id_ = id;
    offset_ = 0;
    partial_.clear();
    versions_.clear();
    rows_.clear();
    ++generation_;
  }
  if (size == offset_) return;
  std::ifstream in(path_, std::ios::binary);
  if (!in) return;
  in.seekg(static_cast<std::streamoff>(offset_));
  std::string chunk(size - offset_, '\0');
  in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  chunk.resize(static_cast<size_t>(in.gcount()));
  offset_ += chunk.size();
  partial_ += chunk;
  size_t start = 0;
  for (size_t end; (end = partial_.find('\n', start)) != std::string::npos; start = end + 1) {
    add_line(partial_.substr(start, end - start));
  }
  partial_.erase(0, start);
}

size_t MetricsHistory::column(const std::string& name) {
  auto [it, added] = column_index_.emplace(name, columns_.size());
  if (added) {
    columns_.push_back(name);
    for (auto& r : rows_) r.push_back(NAN);
  }
  return it->second;
}

void MetricsHistory::add_line(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("version") || !j["version"].is_number()) {
    ++malformed_;
    return;
  }
  const double version = j["version"].get<double>();
  // A resumed run writes again the versions after its checkpoint.
  const auto from = std::lower_bound(versions_.begin(), versions_.end(), version);
  if (from != versions_.end()) ++generation_;
  rows_.erase(rows_.begin() + (from - versions_.begin()), rows_.end());
  versions_.erase(from, versions_.end());
  std::vector<double> row(columns_.size(), NAN);
  for (const auto& [key, value] : j.items()) {
    const size_t c = column(key);
    if (row.size() < columns_.size()) row.resize(columns_.size(), NAN);
    row[c] = value.is_number() ? value.get<double>() : NAN;
  }
  versions_.push_back(version);
  rows_.push_back(std::move(row));
}

nlohmann::json MetricsHistory::since(double since_version, size_t max_rows) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto first = std::upper_bound(versions_.begin(), versions_.end(), since_version) - versions_.begin();
  const size_t end = std::min(rows_.size(), static_cast<size_t>(first) + max_rows);
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = static_cast<size_t>(first); i < end; ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (double v : rows_[i]) r.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
    rows.push_back(std::move(r));
  }
  const double last_version = end > 0 && end > static_cast<size_t>(first) ? versions_[end - 1] : since_version;
  return {{"columns", columns_}, {"rows", std::move(rows)}, {"last_version", last_version},
          {"more", end < rows_.size()}, {"generation", generation_}};
}

double MetricsHistory::last(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = column_index_.find(name);
  if (it == column_index_.end() || rows_.empty()) return NAN;
  return rows_.back()[it->second];
}

size_t MetricsHistory::rows() const {
  std::lock_guard<std::mutex> lock(mu_);
  return rows_.size();
}

size_t MetricsHistory::malformed_lines() const {
  std::lock_guard<std::mutex> lock(mu_);
  return malformed_;
}

}  // namespace irvic::learner::live
