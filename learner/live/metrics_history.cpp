#include "learner/live/metrics_history.h"

#include <lzma.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

namespace irvic::learner::live {

MetricsHistory::MetricsHistory(std::string jsonl_path, std::string xz_path)
    : path_(std::move(jsonl_path)), xz_path_(std::move(xz_path)) {}

void MetricsHistory::add_lines(std::string& text) {
  size_t start = 0;
  for (size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    add_line(text.substr(start, end - start));
  }
  text.erase(0, start);
}

// The whole archive, decompressed with liblzma; a damaged one keeps what came
// out before the damage and counts one malformed line.
void MetricsHistory::read_archive() {
  archive_read_ = true;
  std::ifstream in(xz_path_, std::ios::binary);
  if (!in) return;
  lzma_stream z = LZMA_STREAM_INIT;
  if (lzma_stream_decoder(&z, UINT64_MAX, 0) != LZMA_OK) return;
  std::vector<uint8_t> input(1 << 16), output(1 << 16);
  std::string text;
  lzma_ret ret = LZMA_OK;
  while (ret == LZMA_OK) {
    if (z.avail_in == 0 && in) {
      in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(input.size()));
      z.next_in = input.data();
      z.avail_in = static_cast<size_t>(in.gcount());
    }
    z.next_out = output.data();
    z.avail_out = output.size();
    ret = lzma_code(&z, in ? LZMA_RUN : LZMA_FINISH);
    text.append(reinterpret_cast<const char*>(output.data()), output.size() - z.avail_out);
    add_lines(text);
  }
  lzma_end(&z);
  if (ret != LZMA_STREAM_END || !text.empty()) ++malformed_;
}

void MetricsHistory::refresh() {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) {
    std::lock_guard<std::mutex> lock(mu_);
    if (!xz_path_.empty() && !archive_read_ && ::stat(xz_path_.c_str(), &st) == 0) read_archive();
    return;
  }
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
  add_lines(partial_);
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

nlohmann::json MetricsHistory::since(double since_version, size_t max_rows, const std::vector<std::string>& only) const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<size_t> picked;
  std::vector<std::string> names;
  for (size_t c = 0; c < columns_.size() && only.empty(); ++c) picked.push_back(c);
  for (const auto& name : only) {
    if (const auto it = column_index_.find(name); it != column_index_.end()) picked.push_back(it->second);
  }
  for (size_t c : picked) names.push_back(columns_[c]);
  const auto first = std::upper_bound(versions_.begin(), versions_.end(), since_version) - versions_.begin();
  const size_t end = std::min(rows_.size(), static_cast<size_t>(first) + max_rows);
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = static_cast<size_t>(first); i < end; ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (size_t c : picked) r.push_back(std::isfinite(rows_[i][c]) ? nlohmann::json(rows_[i][c]) : nlohmann::json());
    rows.push_back(std::move(r));
  }
  const double last_version = end > 0 && end > static_cast<size_t>(first) ? versions_[end - 1] : since_version;
  return {{"columns", names}, {"rows", std::move(rows)}, {"last_version", last_version},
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
