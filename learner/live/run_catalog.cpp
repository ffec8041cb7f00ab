#include "learner/live/run_catalog.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/system/clock.h"
#include "learner/run_paths.h"

namespace irvic::learner::live {
namespace fs = std::filesystem;

ServedRun::ServedRun(std::string n, std::string d, const LiveSnapshot* s)
    : name(std::move(n)), dir(d), history(RunPaths(d).metrics_jsonl(), RunPaths(d).metrics_jsonl_xz()), snapshot(s) {}

std::unique_ptr<RunCatalog> RunCatalog::of_learner(const std::string& run_dir, const std::string& name,
                                                   const LiveSnapshot* snapshot) {
  std::unique_ptr<RunCatalog> c(new RunCatalog());
  c->runs_.push_back(std::make_unique<ServedRun>(name, run_dir, snapshot));
  return c;
}

std::unique_ptr<RunCatalog> RunCatalog::of_folders(std::vector<std::string> roots) {
  for (const auto& r : roots) {
    if (!fs::is_directory(r)) throw std::runtime_error(r + " is not a folder: name folders that hold run directories");
  }
  std::unique_ptr<RunCatalog> c(new RunCatalog());
  c->roots_ = std::move(roots);
  c->rescan();
  return c;
}

void RunCatalog::add_if_new(const std::string& dir, const std::string& name) {
  for (const auto& r : runs_) {
    if (r->dir == dir) return;
  }
  runs_.push_back(std::make_unique<ServedRun>(name, dir, nullptr));
}

void RunCatalog::rescan() {
  std::lock_guard<std::mutex> lock(mu_);
  if (roots_.empty()) return;
  const double now = system::monotonic_s();
  if (now - last_scan_s_ < 5.0) return;
  last_scan_s_ = now;
  for (const auto& root : roots_) {
    std::vector<std::pair<std::string, std::string>> found;
    const fs::path base = fs::path(root).lexically_normal();
    std::error_code ec;
    const auto consider = [&](const fs::path& dir) {
      const RunPaths paths(dir.string());
      if (fs::exists(paths.metrics_jsonl(), ec) || fs::exists(paths.metrics_jsonl_xz(), ec)) {
        std::string rel = fs::relative(dir, base, ec).string();
        if (rel.empty() || rel == ".") rel = base.filename().string();
        found.emplace_back(dir.string(), rel);
      }
    };
    consider(base);
    for (fs::recursive_directory_iterator it(base, fs::directory_options::skip_permission_denied, ec), end;
         !ec && it != end; it.increment(ec)) {
      // A run's own folders hold no runs; six levels is deeper than any study's layout.
      if (!it->is_directory(ec) || it.depth() > 6 || RunPaths::is_own_folder(it->path().string())) {
        if (it->is_directory(ec)) it.disable_recursion_pending();
        continue;
      }
      consider(it->path());
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    for (const auto& [dir, name] : found) add_if_new(dir, name);
  }
}

ServedRun* RunCatalog::at(size_t index) {
  std::lock_guard<std::mutex> lock(mu_);
  return index < runs_.size() ? runs_[index].get() : nullptr;
}

size_t RunCatalog::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return runs_.size();
}

ServedRun* RunCatalog::live_run() {
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& r : runs_) {
    if (r->snapshot) return r.get();
  }
  return nullptr;
}

nlohmann::json RunCatalog::describe() {
  rescan();
  std::lock_guard<std::mutex> lock(mu_);
  nlohmann::json out = nlohmann::json::array();
  std::error_code ec;
  for (size_t i = 0; i < runs_.size(); ++i) {
    ServedRun& r = *runs_[i];
    const RunPaths paths(r.dir);
    r.history.refresh();
    const bool finished = fs::exists(paths.done(), ec);
    std::string live_view;
    if (std::ifstream f(paths.live_view()); f) std::getline(f, live_view);
    out.push_back({{"index", i},
                   {"name", r.name},
                   {"dir", r.dir},
                   {"live", r.snapshot != nullptr},
                   {"finished", finished},
                   {"heatmap", fs::exists(paths.heatmap_png(), ec)},
                   {"live_view", finished ? "" : live_view},
                   {"rows", r.history.rows()}});
  }
  return out;
}

}  // namespace irvic::learner::live
