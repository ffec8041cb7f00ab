#pragma once
// How far a run has come and how fast: the counters a checkpoint keeps, the
// last episodes and policy lags, the rates and the method's last metrics, as
// the progress line and irvic-stats' reply report them.
#include <cstdint>
#include <string>
#include <vector>

#include "common/methods/method.h"
#include "irvic/wire.pb.h"
#include "learner/rate_window.h"
#include "learner/training_stats.h"

namespace irvic::learner {

// What a checkpoint keeps of a run's progress.
struct RunCounters {
  uint64_t version = 0;
  uint64_t env_steps = 0;
  uint64_t updates = 0;
  uint64_t episodes_elsewhere = 0;  // ended in other data-parallel ranks' batches
  double elapsed_before_s = 0.0;    // from earlier runs of this run dir
};

class TrainingProgress {
 public:
  TrainingProgress(int episode_window, std::string headline_metric)
      : episodes_(episode_window), headline_metric_(std::move(headline_metric)) {}

  RunCounters counters;

  // This start's clock (and the rates' first samples).
  void start_clock(double now_s);
  double elapsed_s() const;
  void add_lag(uint64_t lag) { lags_.add(lag); }
  // After an update of `envs` envs' rollouts of `rollout_steps` steps.
  void count_update(uint64_t envs, int rollout_steps);
  void add_episode(const rollout::EpisodeRecord& e) { episodes_.add(e); }
  void sample_rates(double now_s);
  void set_method_metrics(methods::Metrics m) { method_metrics_ = std::move(m); }

  double steps_per_s() const { return step_rate_.rate(10); }
  const EpisodeWindow& episodes() const { return episodes_; }
  // The method's headline metric's latest value (NaN before the first update).
  double headline_value() const;
  void fill_stats(const std::string& run_name, uint64_t total_env_steps, proto::StatsReply* reply) const;
  std::string progress_line(const std::string& run_name, uint64_t total_env_steps, size_t actors) const;

 private:
  EpisodeWindow episodes_;
  std::string headline_metric_;
  PolicyLagStats lags_;
  RateWindow step_rate_, update_rate_;
  methods::Metrics method_metrics_;
  double started_s_ = 0.0;
};

// 1.23M, 45.6k, 789.
std::string human_count(double v);
// 1h02m, 3m07s; "?" for a negative or unknown time.
std::string human_duration(double s);

}  // namespace irvic::learner
