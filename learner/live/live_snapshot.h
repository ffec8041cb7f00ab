#pragma once
// The learner's latest LiveStats, handed to the live view's threads. The
// learner swaps in a new one; a reader copies the pointer. Neither waits for
// the other longer than that swap, so no client can stall an update.
#include <memory>
#include <mutex>

#include "learner/live/live_stats.h"

namespace irvic::learner::live {

class LiveSnapshot {
 public:
  void publish(LiveStats stats) {
    auto next = std::make_shared<const LiveStats>(std::move(stats));
    std::lock_guard<std::mutex> lock(mu_);
    latest_.swap(next);  // the old one is freed outside the lock, by `next`
  }
  // Null before the first publish.
  std::shared_ptr<const LiveStats> latest() const {
    std::lock_guard<std::mutex> lock(mu_);
    return latest_;
  }

 private:
  mutable std::mutex mu_;
  std::shared_ptr<const LiveStats> latest_;
};

}  // namespace irvic::learner::live
