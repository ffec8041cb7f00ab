#pragma once
// The learner's parts and what it counts, shared by learner.cpp (the loop)
// and learner_checkpoints.cpp (its state in and out of checkpoints).
#include <memory>
#include <string>

#include "common/env/random.h"
#include "common/methods/method.h"
#include "common/wire/checkpoint_codec.h"
#include "learner/actor_service.h"
#include "learner/batcher.h"
#include "learner/checkpoint_schedule.h"
#include "learner/data_parallel/gloo_group.h"
#include "learner/evaluation_schedule.h"
#include "learner/live/live_view.h"
#include "learner/learner.h"
#include "learner/metrics_log.h"
#include "learner/run_directory.h"
#include "learner/skipped_updates.h"
#include "learner/training_progress.h"

namespace irvic::learner {

struct Learner::State {
  LearnerOptions opt;
  proto::RunConfig& config = opt.config;
  std::unique_ptr<RunDirectory> run_dir;  // first made, last released (its lock)
  std::unique_ptr<CheckpointSchedule> checkpoints;  // the writer only; finishes its write before run_dir goes
  std::unique_ptr<GlooGroup> group;       // data-parallel runs only
  std::unique_ptr<methods::LearnerMethod> method;
  std::unique_ptr<ActorService> actors;
  std::unique_ptr<Batcher> batcher;
  std::unique_ptr<MetricsLog> metrics;             // the writer only
  std::unique_ptr<EvaluationSchedule> evaluation;  // the writer of goal-driven runs with evaluation.interval_env_steps
  std::unique_ptr<TrainingProgress> progress;
  std::unique_ptr<live::LiveView> live_view;       // the writer, unless runtime.live_view.enabled is false
  MetricRow last_row;                               // the last metrics row, for the live view
  RunCounters& counters() { return progress->counters; }
  std::string control_endpoint;
  env::Rng rng{0};
  SkippedUpdates skipped;
  double last_progress_s = 0.0;
  double last_housekeeping_s = 0.0;
  double last_update_end_s = 0.0;
  double last_busy_end_s = 0.0;  // the end of the last update (and its evaluation)

  uint64_t episodes() const { return actors->episodes() + progress->counters.episodes_elsewhere; }
  // Checkpoints, metrics, evaluation and the done file: rank 0 of a
  // data-parallel run, or the one learner.
  bool writer() const { return !group || group->rank() == 0; }

  methods::ParameterView current_parameters() const {
    methods::ParameterView p;
    p.version = progress->counters.version;
    p.flat = method->parameters();
    p.size = method->parameter_count();
    p.state = method->actor_state();
    return p;
  }

  enum class Step { Idle, Updated, Stop };
  Step try_update(bool stop_requested);
  void write_metrics_row(const methods::Metrics& m, double envs, double lag_sum, double wait_ms, double update_ms,
                         double collective_ms);
  wire::CheckpointData checkpoint_data() const;
  void final_checkpoint();
  void resume();
  // Every validation's parameters to validated/ (evaluation.keep_validated_parameters).
  void keep_validated_parameters();
  void share_state();
  void restore_counters(const wire::CheckpointData& d);
  void progress_line();
  void start_live_view();
  void publish_live_stats();
};

}  // namespace irvic::learner
