#pragma once
// Rates over sliding windows (steps/s over the last 10 s and 60 s) from
// samples of a growing counter.
#include <cstdint>
#include <deque>
#include <utility>

namespace irvic::learner {

class RateWindow {
 public:
  // Records the counter's value at time t (seconds); keeps `horizon_s` of history.
  void sample(double t, uint64_t value, double horizon_s = 65.0) {
    if (!samples_.empty() && t - samples_.back().first < 0.25) {
      samples_.back().second = value;
    } else {
      samples_.emplace_back(t, value);
    }
    while (samples_.size() > 2 && t - samples_[1].first > horizon_s) samples_.pop_front();
  }
  // Rate over (at most) the last `window_s` seconds; 0 with too little history.
  double rate(double window_s) const {
    if (samples_.size() < 2) return 0.0;
    const auto& last = samples_.back();
    const std::pair<double, uint64_t>* first = &samples_.front();
    for (const auto& s : samples_) {
      if (last.first - s.first <= window_s) {
        first = &s;
        break;
      }
    }
    const double dt = last.first - first->first;
    return dt > 0 ? static_cast<double>(last.second - first->second) / dt : 0.0;
  }

 private:
  std::deque<std::pair<double, uint64_t>> samples_;
};

}  // namespace irvic::learner
