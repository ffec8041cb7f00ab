#include "learner/run_directory.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/config/run_config.h"
#include "learner/checkpoints.h"
#include "learner/run_paths.h"

namespace irvic::learner {
namespace fs = std::filesystem;
namespace {

std::string read_or_create_run_id(const std::string& run_dir) {
  const std::string path = RunPaths(run_dir).run_id();
  std::ifstream in(path);
  std::string id;
  if (in && std::getline(in, id) && !id.empty()) return id;
  std::random_device rd;
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%08x%08x", rd(), rd());
  id = buf;
  std::ofstream(path) << id << "\n";
  return id;
}

// Non-finite parameters would replace a good checkpoint (or artifact) with
// one nothing can resume or transfer from.
void require_finite(const wire::CheckpointData& data, const std::string& what) {
  if (!std::all_of(data.parameters.begin(), data.parameters.end(), [](float v) { return std::isfinite(v); })) {
    throw std::runtime_error("not writing " + what + " v" + std::to_string(data.version) +
                             ": its parameters are not finite; the ones before it are kept");
  }
}

}  // namespace

RunDirectory::RunDirectory(std::string path) : path_(std::move(path)) {
  fs::create_directories(path_);
  lock_ = std::make_unique<RunDirLock>(path_);
  run_id_ = read_or_create_run_id(path_);
}

std::optional<wire::CheckpointData> RunDirectory::latest_checkpoint(std::string* loaded_path) const {
  return load_latest_checkpoint(RunPaths(path_).checkpoints(), loaded_path);
}

std::string RunDirectory::write_checkpoint(const wire::CheckpointData& data, int keep) const {
  require_finite(data, "checkpoint");
  return learner::write_checkpoint(RunPaths(path_).checkpoints(), data, keep);
}

void RunDirectory::write_artifact(const wire::CheckpointData& data, const std::string& description) const {
  require_finite(data, "transfer artifact");
  const RunPaths paths(path_);
  learner::write_checkpoint(paths.artifact(), data, 1);
  const std::string json = paths.artifact_description();
  {
    std::ofstream f(json + ".tmp");
    f << nlohmann::json{{"version", data.version}, {"env_steps", data.env_steps},
                        {"method", nlohmann::json::parse(description)}}
             .dump()
      << "\n";
  }
  fs::rename(json + ".tmp", json);
  spdlog::info("transfer artifact v{}: {}", data.version, description);
}

void RunDirectory::save_config(const proto::RunConfig& config) const {
  config::save_run_config(config, RunPaths(path_).config());
}

void RunDirectory::write_endpoint(const std::string& endpoint) const {
  std::ofstream(RunPaths(path_).endpoint()) << endpoint << "\n";
}

void RunDirectory::write_live_view(const std::string& url) const {
  std::ofstream(RunPaths(path_).live_view()) << url << "\n";
}

void RunDirectory::clear_live_view() const {
  std::error_code ec;
  fs::remove(RunPaths(path_).live_view(), ec);
}

void RunDirectory::write_validated(const wire::CheckpointData& data) const {
  require_finite(data, "validated parameters");
  learner::write_checkpoint(RunPaths(path_).validated(), data, std::numeric_limits<int>::max());
}

void RunDirectory::cut_validated_after(uint64_t version) const {
  for (const auto& [path, data] : load_checkpoints(RunPaths(path_).validated())) {
    if (data.version > version) fs::remove(path);
  }
}

void RunDirectory::record_resume(uint64_t version, uint64_t env_steps, const std::string& checkpoint) const {
  const std::time_t now = std::time(nullptr);
  char at[32];
  std::strftime(at, sizeof(at), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const nlohmann::json line{{"version", version}, {"env_steps", env_steps}, {"checkpoint", checkpoint}, {"at", at}};
  std::ofstream f(RunPaths(path_).resumes_jsonl(), std::ios::app);
  f << line.dump() << "\n";
  if (!f.flush()) throw std::runtime_error("cannot append to " + RunPaths(path_).resumes_jsonl());
}

void RunDirectory::write_done(const std::string& json) const {
  const std::string path = RunPaths(path_).done();
  {
    std::ofstream f(path + ".tmp");
    f << json;
    if (!f.flush()) throw std::runtime_error("cannot write " + path + ".tmp: " + std::strerror(errno));
  }
  fs::rename(path + ".tmp", path);
}

void RunDirectory::clear_done() const {
  std::error_code ec;
  fs::remove(RunPaths(path_).done(), ec);
}

}  // namespace irvic::learner
