#include "learner/checkpoints.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace irvic::learner {
namespace fs = std::filesystem;
namespace {

std::vector<fs::path> checkpoint_files(const std::string& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("ckpt-", 0) == 0 && e.path().extension() == ".pb") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());  // zero-padded versions sort by name
  return files;
}

// The cause in words ("No space left on device"), for errors a user must act on.
std::string failure(const std::string& what, const std::string& path) {
  return what + " " + path + " failed: " + std::strerror(errno);
}

void write_all(int fd, const std::string& bytes, const std::string& path) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) throw std::runtime_error(failure("writing checkpoint", path));
    done += static_cast<size_t>(n);
  }
}

}  // namespace

std::string write_checkpoint(const std::string& dir, const wire::CheckpointData& data, int keep) {
  fs::create_directories(dir);
  char name[64];
  std::snprintf(name, sizeof(name), "ckpt-%012llu.pb", static_cast<unsigned long long>(data.version));
  const std::string path = (fs::path(dir) / name).string();
  const std::string tmp = path + ".tmp";
  const std::string bytes = wire::encode_checkpoint(data);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(failure("creating checkpoint", tmp));
  try {
    write_all(fd, bytes, tmp);
    if (::fsync(fd) != 0) throw std::runtime_error(failure("fsync of checkpoint", tmp));
    const int closed = ::close(fd);
    fd = -1;
    if (closed != 0) throw std::runtime_error(failure("closing checkpoint", tmp));
  } catch (...) {
    if (fd >= 0) ::close(fd);
    std::error_code ignored;
    fs::remove(tmp, ignored);  // no partial file; the checkpoints before it stay as they were
    throw;
  }
  fs::rename(tmp, path);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  auto files = checkpoint_files(dir);
  while (static_cast<int>(files.size()) > keep) {
    fs::remove(files.front());
    files.erase(files.begin());
  }
  return path;
}

std::vector<std::pair<std::string, wire::CheckpointData>> load_checkpoints(const std::string& dir) {
  std::vector<std::pair<std::string, wire::CheckpointData>> out;
  for (const auto& path : checkpoint_files(dir)) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    try {
      out.emplace_back(path.string(), wire::decode_checkpoint(ss.str()));
    } catch (const std::exception& e) {
      spdlog::warn("skipping checkpoint {}: {}", path.string(), e.what());
    }
  }
  return out;
}

std::optional<wire::CheckpointData> load_latest_checkpoint(const std::string& dir, std::string* loaded_path) {
  const auto files = checkpoint_files(dir);
  std::string rejected;
  for (auto it = files.rbegin(); it != files.rend(); ++it) {
    std::ifstream f(*it, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    try {
      auto data = wire::decode_checkpoint(ss.str());
      if (loaded_path) *loaded_path = it->string();
      return data;
    } catch (const std::exception& e) {
      spdlog::warn("skipping checkpoint {}: {}; trying the one before it", it->string(), e.what());
      rejected += "\n  " + it->string() + ": " + e.what();
    }
  }
  if (!files.empty()) {
    // Training from scratch would write new checkpoints over the evidence.
    throw std::runtime_error("no valid checkpoint in " + dir + ":" + rejected +
                             "\nmove " + dir + " aside to start this run over, or use a new run dir");
  }
  return std::nullopt;
}

}  // namespace irvic::learner
