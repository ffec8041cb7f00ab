#pragma once
// The schedules of option discovery (shared/design/algorithm.md section 3):
// the VALOR option curriculum and the beta schedules. Plain C++, stepped once
// per update, so their rules can be tested step by step.
#include <cstdint>
#include <deque>
#include <vector>

#include "common/rollout/method_state.h"
#include "irvic/config.pb.h"

namespace irvic::methods {

class OptionCurriculum {
 public:
  // What the last after_update decided, logged as its number
  // (metrics column curriculum_decision): why K did not grow.
  enum class Decision {
    kGrew = 0,
    kNotACheck = 1,       // not a multiple of curriculum_interval
    kWindowFilling = 2,   // fewer than curriculum_window updates since the last change
    kBelowThreshold = 3,  // the window's mean log q <= log(curriculum_threshold), and no other rule grew K
    kAtCeiling = 4,       // K is at ceiling()
    kDisabled = 5,        // curriculum false
  };

  explicit OptionCurriculum(const proto::OptionConfig& config);
  int num_options() const { return options_; }
  // The K it stops at: curriculum_max_options, or max_options without it.
  int ceiling() const;
  // After update number `update` (1, 2, ...) with its batch-mean log q and
  // the number of options reached reliably. Returns true when K grew.
  bool after_update(uint64_t update, double mean_log_q, int options_reached);
  Decision last_decision() const { return decision_; }
  // Mean log q over the window since the last change (NaN when empty).
  double window_mean_log_q() const;
  // Starts the window over, as after a change of K (an option was moved).
  void restart_window();

  // As "curriculum.options", "curriculum.history" and
  // "curriculum.updates_at_k" (checkpoints from before typed state: one float
  // array "curriculum", read too; from before the patience rule: the updates
  // at K count from the resume).
  void save(rollout::MethodState& state) const;
  void restore(const rollout::MethodState& state);

 private:
  proto::OptionConfig config_;
  int options_;
  std::deque<double> history_;  // since the last change, at most `window` values
  uint64_t updates_at_k_ = 0;    // since the last change
  Decision decision_ = Decision::kNotACheck;
};

class BetaSchedule {
 public:
  explicit BetaSchedule(const proto::OptionConfig& config);
  // Weight of the bottleneck for the next update, after `updates` updates and
  // `episodes` episodes.
  double beta(uint64_t updates, uint64_t episodes) const;
  // Whether z is sampled (mu + sigma * eps) or stays at its mean.
  bool noise_on() const;
  // After update number `update` with its batch-mean empowerment (nats).
  void after_update(uint64_t update, double empowerment);
  // The update at which the reference gate opened (0: not yet).
  uint64_t gate_opened_at() const { return gate_opened_at_; }

  // As "beta_schedule.gate_opened_at" and "beta_schedule.empowerment" (before
  // typed state: one float array "beta_schedule", read too).
  void save(rollout::MethodState& state) const;
  void restore(const rollout::MethodState& state);

 private:
  proto::OptionConfig config_;
  uint64_t gate_opened_at_ = 0;
  std::deque<double> empowerment_;
};

}  // namespace irvic::methods
