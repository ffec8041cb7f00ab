#pragma once
// A skipped update (non-finite loss or gradient) applied nothing. Many in a
// row mean the run cannot go on: it stops with its last good checkpoint
// rather than train on nothing.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/methods/method.h"

namespace irvic::learner {

class SkippedUpdates {
 public:
  static constexpr int kMaxInARow = 20;

  // Whether the update with metrics `m` was skipped.
  bool note(const methods::Metrics& m) {
    const auto it =
        std::find_if(m.begin(), m.end(), [](const auto& kv) { return kv.first == methods::kUpdateSkipped; });
    const bool skipped = it != m.end() && it->second != 0.0;
    in_a_row_ = skipped ? in_a_row_ + 1 : 0;
    return skipped;
  }
  // After a skipped update's drops are counted.
  void stop_if_too_many() const {
    if (in_a_row_ < kMaxInARow) return;
    throw std::runtime_error(std::to_string(in_a_row_) +
                             " updates in a row had a non-finite loss or gradient; the run stops, its newest "
                             "checkpoint holds the last good parameters (see the learner log for dropped "
                             "rollouts and irvic-stats for rejected messages)");
  }

 private:
  int in_a_row_ = 0;
};

}  // namespace irvic::learner
