#include "learner/line_files.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace irvic::learner {

std::vector<std::string> complete_lines(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::string> lines;
  size_t start = 0;
  for (size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', start)) {
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

void rewrite_lines(const std::string& path, const std::vector<std::string>& lines) {
  uintmax_t bytes = 0;
  for (const auto& l : lines) bytes += l.size() + 1;
  if (bytes == std::filesystem::file_size(path)) return;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    for (const auto& l : lines) out << l << "\n";
    if (!out) throw std::runtime_error("cannot rewrite " + path + " for the resume");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace irvic::learner
