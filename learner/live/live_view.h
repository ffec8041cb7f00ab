#pragma once
// A learner's live view: its own run served at an address of its own
// (learner/live/live_server.h) from the snapshot the learner publishes.
#include <memory>
#include <string>

#include "learner/live/live_server.h"
#include "learner/live/live_snapshot.h"
#include "learner/live/run_catalog.h"

namespace irvic::learner::live {

class LiveView {
 public:
  // Starts serving; throws if it cannot bind.
  LiveView(const LiveServerOptions& options, const std::string& run_dir, const std::string& run_name)
      : catalog_(RunCatalog::of_learner(run_dir, run_name, &snapshot_)),
        server_(std::make_unique<LiveServer>(options, *catalog_)),
        url_(server_->start()) {}
  const std::string& url() const { return url_; }
  void publish(LiveStats stats) { snapshot_.publish(std::move(stats)); }

 private:
  LiveSnapshot snapshot_;
  std::unique_ptr<RunCatalog> catalog_;
  std::unique_ptr<LiveServer> server_;  // stops first
  std::string url_;
};

}  // namespace irvic::learner::live
