#pragma once
// The runs a live view serves: a learner's own run (with the snapshot it
// publishes), or every run directory under some folders (irvic-dashboard,
// found again as runs appear): a folder with a metrics.jsonl, or the
// metrics.jsonl.xz of a run archived in results/. A run keeps its index for the server's life.
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "learner/live/live_snapshot.h"
#include "learner/live/metrics_history.h"

namespace irvic::learner::live {

struct ServedRun {
  std::string name;  // the run's name on the page: its folder, relative to the root it was found under
  std::string dir;
  MetricsHistory history;
  const LiveSnapshot* snapshot = nullptr;  // the learner's own run only
  ServedRun(std::string n, std::string d, const LiveSnapshot* s);
};

class RunCatalog {
 public:
  static std::unique_ptr<RunCatalog> of_learner(const std::string& run_dir, const std::string& name,
                                                const LiveSnapshot* snapshot);
  // Throws if a root is not a folder.
  static std::unique_ptr<RunCatalog> of_folders(std::vector<std::string> roots);

  // Looks for new run directories under the roots (at most every 5 s).
  void rescan();
  // Null past the end.
  ServedRun* at(size_t index);
  size_t size() const;
  // The first run with a live snapshot (the learner's own), or null.
  ServedRun* live_run();
  // [{"index", "name", "dir", "live", "finished", "heatmap", "live_view", "rows"}...]
  nlohmann::json describe();

 private:
  RunCatalog() = default;
  void add_if_new(const std::string& dir, const std::string& name);

  mutable std::mutex mu_;
  std::vector<std::string> roots_;
  std::deque<std::unique_ptr<ServedRun>> runs_;
  double last_scan_s_ = -1e9;
};

}  // namespace irvic::learner::live
