#pragma once
// What the learner reports about the data it trains on: the last episodes'
// success, return and length, and the policy lag of the rollouts it used.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>

#include "common/rollout/rollout.h"

namespace irvic::learner {

// The last `capacity` episodes that ended in trained-on rollouts, added in
// batch order, so that the means do not depend on which rollout came first.
class EpisodeWindow {
 public:
  explicit EpisodeWindow(int capacity) : capacity_(capacity) {}
  void add(const rollout::EpisodeRecord& e) {
    episodes_.push_back(e);
    while (static_cast<int>(episodes_.size()) > capacity_) episodes_.pop_front();
  }
  double success_rate() const { return mean([](const rollout::EpisodeRecord& e) { return double(e.success); }); }
  double mean_return() const { return mean([](const rollout::EpisodeRecord& e) { return double(e.episode_return); }); }
  double mean_length() const { return mean([](const rollout::EpisodeRecord& e) { return double(e.length); }); }

 private:
  template <class F>
  double mean(F value) const {
    if (episodes_.empty()) return NAN;
    double sum = 0;
    for (const auto& e : episodes_) sum += value(e);
    return sum / episodes_.size();
  }
  int capacity_;
  std::deque<rollout::EpisodeRecord> episodes_;
};

// Versions between a rollout's parameters and the update that used it: the
// last 200 rollouts' (min, mean, max) and a histogram over the run.
class PolicyLagStats {
 public:
  void add(uint64_t lag) {
    recent_.push_back(lag);
    while (recent_.size() > 200) recent_.pop_front();
    ++histogram_[lag];
  }
  bool empty() const { return recent_.empty(); }
  uint64_t min() const { return *std::min_element(recent_.begin(), recent_.end()); }
  uint64_t max() const { return *std::max_element(recent_.begin(), recent_.end()); }
  double mean() const {
    if (recent_.empty()) return 0.0;
    double sum = 0;
    for (uint64_t l : recent_) sum += static_cast<double>(l);
    return sum / recent_.size();
  }
  const std::map<uint64_t, uint64_t>& histogram() const { return histogram_; }

 private:
  std::deque<uint64_t> recent_;
  std::map<uint64_t, uint64_t> histogram_;
};

}  // namespace irvic::learner
