#pragma once
// Line-oriented files a resume cuts back (metrics.csv / .jsonl,
// evaluation.csv): read their complete lines, write a subsequence back.
#include <string>
#include <vector>

namespace irvic::learner {

// The complete lines of a file (a last line without its newline is a write
// cut short by a crash, and is left out).
std::vector<std::string> complete_lines(const std::string& path);

// Rewrites path with `lines`, a subsequence of its complete lines (temp file,
// rename), unless they are all it holds.
void rewrite_lines(const std::string& path, const std::vector<std::string>& lines);

}  // namespace irvic::learner
