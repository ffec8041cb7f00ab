#pragma once
// A run's metrics.jsonl as the live view serves it: read incrementally (only
// what was appended since the last refresh), one row per parameter version;
// or, where there is none, the metrics.jsonl.xz that results/ archives
// (read once: an archive does not grow).
// A resumed run cuts the rows after its checkpoint and writes them again;
// a row whose version is not past the last one read replaces the rows from
// that version on, so the history always has each version once.
#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace irvic::learner::live {

class MetricsHistory {
 public:
  explicit MetricsHistory(std::string jsonl_path, std::string xz_path = "");

  // Reads the complete lines appended since the last call. A missing file
  // is an empty history; a line that is not a JSON object with a "version"
  // is counted (malformed_lines) and skipped.
  void refresh();

  // {"columns": [...], "rows": [[...], ...], "last_version": V, "more": bool,
  // "generation": G}: the rows with version > since_version, at most max_rows
  // of them, each with one value per column (null where a row has none).
  // G changes when rows already served were cut (a resume): a follower then
  // reads again from version 0.
  // `only`: just these columns (those the history has, in this order); empty: all.
  nlohmann::json since(double since_version, size_t max_rows, const std::vector<std::string>& only = {}) const;
  // The value of `column` in the last row (NaN if none).
  double last(const std::string& column) const;
  size_t rows() const;
  size_t malformed_lines() const;

 private:
  void add_line(const std::string& line);
  void add_lines(std::string& text);  // the complete lines of text; what is left stays
  void read_archive();
  size_t column(const std::string& name);

  std::string path_;
  std::string xz_path_;
  bool archive_read_ = false;
  mutable std::mutex mu_;
  uint64_t file_id_ = 0;  // the inode read so far: a rewrite starts over
  uint64_t offset_ = 0;
  std::string partial_;   // a last line not yet ended by '\n'
  std::vector<std::string> columns_;
  std::unordered_map<std::string, size_t> column_index_;
  std::vector<double> versions_;
  std::vector<std::vector<double>> rows_;
  size_t malformed_ = 0;
  uint64_t generation_ = 0;
};

}  // namespace irvic::learner::live
