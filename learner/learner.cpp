#include "learner/learner.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include "common/config/run_config.h"
#include "common/env/seed_streams.h"
#include "common/methods/learner_registry.h"
#include "common/system/clock.h"
#include "common/wire/frozen_model_codec.h"
#include "learner/data_parallel/rank_agreement.h"
#include "learner/frozen_models.h"
#include "learner/learner_state.h"

namespace irvic::learner {

// One A2C update when a batch is queued: the batch, the update, the credits
// for the next rollouts, the metrics row. Data-parallel learners first agree
// on stopping and on what every rank's batch holds (a rank asked to stop
// joins without a batch, and then no rank updates); the update sums their
// gradients.
Learner::State::Step Learner::State::try_update(bool stop_requested) {
  RunCounters& c = counters();
  std::vector<const QueuedRollout*> parts;
  if (!stop_requested) parts = actors->next_batch(c.version);
  if (parts.empty() && !stop_requested) return Step::Idle;
  BatchSummary local;
  local.stop = stop_requested;
  for (const QueuedRollout* q : parts) {
    local.envs += q->num_envs;
    const uint64_t lag = c.version - q->param_version;
    local.lag_sum += static_cast<double>(lag) * q->num_envs;
    progress->add_lag(lag);
    for (const auto& ep : q->message->rollout().episodes()) {
      local.episodes.push_back({ep.episode_return(), ep.length(), ep.success()});
    }
  }
  const double collective_before_s = group ? group->collective_s() : 0.0;
  BatchAgreement agreed;
  if (group) {
    agreed = agree_on_batch(*group, local);
    if (agreed.stop) return Step::Stop;
  }
  const double envs = group ? agreed.envs : local.envs;
  const double lag_sum = group ? agreed.lag_sum : local.lag_sum;
  const double t_start = system::monotonic_s();
  methods::Batch& batch = batcher->assemble(parts);
  batch.global_envs = static_cast<int64_t>(envs);
  methods::Metrics m = method->update(batch);
  const double t_updated = system::monotonic_s();
  const bool update_skipped = skipped.note(m);
  actors->release_batch(parts.size(), !update_skipped);
  if (update_skipped) {
    spdlog::warn("update {} skipped: its loss or gradient is not finite ({} rollouts dropped)", c.updates + 1,
                 parts.size());
    skipped.stop_if_too_many();
  }
  progress->count_update(static_cast<uint64_t>(envs), config.a2c().rollout_steps());
  // The next rollouts first: the actors sample while this update is logged.
  actors->set_version(c.version);
  actors->grant_credits();
  // After the counters: a rank lost in this sum leaves a state that a
  // checkpoint can keep.
  const size_t local_episodes = local.episodes.size();
  const std::vector<rollout::EpisodeRecord> ended =
      group ? combine_after_update(*group, agreed, local, m) : std::move(local.episodes);
  for (const auto& e : ended) progress->add_episode(e);
  c.episodes_elsewhere += ended.size() - local_episodes;
  progress->set_method_metrics(m);
  const double now = system::monotonic_s();
  // Where the time between updates goes: waiting for rollouts vs updating.
  const double wait_ms = last_update_end_s > 0 ? 1e3 * (t_start - last_update_end_s) : 0.0;
  last_update_end_s = now;
  progress->sample_rates(now);
  if (!writer()) return Step::Updated;

  // Data-parallel: the time this update spent in collectives, waits for slower ranks included.
  const double collective_ms = group ? 1e3 * (group->collective_s() - collective_before_s) : NAN;
  write_metrics_row(m, envs, lag_sum, wait_ms, 1e3 * (t_updated - t_start), collective_ms);
  if (method->checkpoint_requested()) checkpoints->requested(c.updates);
  std::string why;
  if (method->artifact_improved(&why)) run_dir->write_artifact(checkpoint_data(), why);
  return Step::Updated;
}

void Learner::State::write_metrics_row(const methods::Metrics& m, double envs, double lag_sum, double wait_ms,
                                       double update_ms, double collective_ms) {
  const RunCounters& c = progress->counters;
  const EpisodeWindow& window = progress->episodes();
  MetricRow row{{"version", static_cast<double>(c.version)},
                {"env_steps", static_cast<double>(c.env_steps)},
                {"elapsed_s", progress->elapsed_s()},
                {"steps_per_s", progress->steps_per_s()},
                {"policy_lag", lag_sum / envs},
                {"batch_envs", envs},
                {"episodes", static_cast<double>(episodes())},
                {"success_rate", window.success_rate()},
                {"episode_return", window.mean_return()},
                {"episode_length", window.mean_length()},
                {"actors", static_cast<double>(actors->actors().size())},
                {"wait_ms", wait_ms},
                {"update_ms", update_ms}};
  if (group) row.emplace_back("collective_ms", collective_ms);
  row.insert(row.end(), m.begin(), m.end());
  metrics->append(row);
  last_row = std::move(row);
}

void Learner::State::start_live_view() {
  const auto& lv = config.runtime().live_view();
  if (!writer() || !lv.enabled()) return;
  live::LiveServerOptions o;
  o.address = lv.address();
  o.port = lv.port();
  live_view = std::make_unique<live::LiveView>(o, run_dir->path(), config.name());
  run_dir->write_live_view(live_view->url());
  spdlog::info("live view of run {}: {} (Prometheus: {}metrics)", config.name(), live_view->url(), live_view->url());
}

// What the live view shows, every half second: irvic-stats' reply and the last row.
void Learner::State::publish_live_stats() {
  if (!live_view) return;
  proto::StatsReply reply;
  actors->fill_stats(&reply);
  live::LiveStats stats = live::live_stats_from(reply);
  stats.last_row = last_row;
  live_view->publish(std::move(stats));
}

void Learner::State::progress_line() {
  std::printf("%s\n", progress->progress_line(config.name(), config.runtime().total_env_steps(),
                                              actors->actors().size())
                          .c_str());
  std::fflush(stdout);
  last_progress_s = system::monotonic_s();
}

Learner::Learner(LearnerOptions options) : s_(std::make_unique<State>()) {
  s_->opt = std::move(options);
  config::validate(s_->config);
}

Learner::~Learner() = default;

std::string Learner::start() {
  State& s = *s_;
  s.run_dir = std::make_unique<RunDirectory>(s.opt.run_dir);
  s.rng.seed_with(env::seed_streams::learner(s.config.seed()));
  if (const auto& dp = s.config.runtime().data_parallel(); dp.world_size() > 1) {
    GlooGroupOptions go;
    go.rank = dp.rank();
    go.world_size = dp.world_size();
    std::tie(go.store_host, go.store_port) = config::store_host_port(dp.store_address());
    go.interface_address = dp.interface_address();
    go.timeout_s = dp.timeout_s();
    spdlog::info("data-parallel learner {} of {}: joining the others at {}", go.rank, go.world_size,
                 dp.store_address());
    s.group = std::make_unique<GlooGroup>(go);
  }
  s.method = methods::make_learner_method(s.config, s.group.get());
  s.progress = std::make_unique<TrainingProgress>(s.config.runtime().episode_window(), s.method->headline_metric());
  auto fields = rollout::common_fields(config::env_spec(s.config).view_size);
  for (auto& f : s.method->extra_fields()) fields.push_back(f);
  s.batcher = std::make_unique<Batcher>(fields, s.config.a2c().rollout_steps(), config::env_spec(s.config).view_size);
  ActorService::require_rollouts_fit(s.config, s.run_dir->run_id(), fields);
  if (s.writer()) s.evaluation = EvaluationSchedule::make(s.config, s.run_dir->path(), [&s] { return s.progress->elapsed_s(); });
  if (s.evaluation && s.config.evaluation().keep_validated_parameters()) s.keep_validated_parameters();

  ActorServiceOptions ao;
  ao.config = &s.config;
  ao.run_id = s.run_dir->run_id();
  ao.incarnation = system::os_random_u64();
  ao.method = s.method.get();
  ao.rollout_fields = fields;
  ao.curve = s.opt.curve;
  if (auto frozen = load_frozen_model(s.config)) {
    ao.frozen_model.emplace();
    wire::encode_frozen_model(*frozen, &*ao.frozen_model);
    spdlog::info("serving a frozen {} model ({} parameters) from {} for the exploration bonus",
                 proto::BonusConfig::Kind_Name(s.config.method().goal().bonus().kind()), frozen->parameters.size(),
                 frozen->source.name());
  }
  s.actors = std::make_unique<ActorService>(std::move(ao));
  s.actors->on_stats([&s](proto::StatsReply* r) {
    s.progress->fill_stats(s.config.name(), s.config.runtime().total_env_steps(), r);
  });

  if (s.writer()) {
    s.resume();
    s.checkpoints = std::make_unique<CheckpointSchedule>(
        *s.run_dir, s.config.runtime(), [&s] { return s.checkpoint_data(); }, [&s] { s.metrics->flush(); });
  }
  if (s.group) s.share_state();
  // Only after the resume check: a refused start must leave the run's config as it was.
  s.run_dir->save_config(s.config);
  s.actors->start_shared_parameters();
  if (s.writer()) {
    s.metrics = std::make_unique<MetricsLog>(s.run_dir->path(), s.counters().version);
    if (const size_t cut = s.metrics->dropped_rows(); cut > 0) {
      spdlog::warn("metrics.csv: cut {} rows after v{}, the work since that checkpoint that this resume redoes",
                   cut, s.counters().version);
    }
  }
  if (s.evaluation) {
    if (const size_t cut = s.evaluation->start_at(s.counters().env_steps); cut > 0) {
      spdlog::warn("evaluation.csv: cut {} evaluations after {} env steps, which this resume redoes", cut,
                   s.counters().env_steps);
    }
  }
  if (s.writer() && s.counters().env_steps < s.config.runtime().total_env_steps()) s.run_dir->clear_done();

  s.control_endpoint = s.actors->bind(s.config.runtime().learner_url());
  s.start_live_view();  // before the endpoint file: launch.sh reads both once that one is there
  s.run_dir->write_endpoint(s.control_endpoint);
  spdlog::info("learner of run {} ({}) listening on {}", s.config.name(), s.run_dir->run_id(), s.control_endpoint);
  return s.control_endpoint;
}

int Learner::run() {
  State& s = *s_;
  if (!s.actors) start();
  const RunCounters& c = s.counters();
  const double started_s = system::monotonic_s();
  s.progress->start_clock(started_s);
  s.last_progress_s = s.last_housekeeping_s = s.last_busy_end_s = started_s;
  if (s.checkpoints) s.checkpoints->start(started_s, c.updates);
  const auto& rt = s.config.runtime();
  std::string reason = "stopped";
  try {
    while (true) {
      const bool stop_requested = s.opt.stop && s.opt.stop->load();
      if (stop_requested && !s.group) {
        reason = "the learner was stopped";
        break;
      }
      if (c.env_steps >= rt.total_env_steps()) {
        reason = "the step budget is reached";
        if (s.evaluation) s.evaluation->final_test(s.current_parameters(), c.env_steps);
        break;
      }
      s.actors->poll(s.actors->batch_ready() || stop_requested ? 0 : 20);
      const State::Step step = s.try_update(stop_requested);
      if (step == State::Step::Stop) {
        reason = "a learner of the data-parallel run was stopped";
        break;
      }
      if (step == State::Step::Updated) {
        if (s.evaluation) s.evaluation->maybe_validate(s.current_parameters(), c.env_steps);
        s.last_busy_end_s = system::monotonic_s();
      }
      s.actors->grant_credits();

      const double now = system::monotonic_s();
      if (now - s.last_housekeeping_s > 0.5) {
        s.actors->housekeeping(now, now - s.last_busy_end_s);
        // The metrics on disk at most half a second behind: the live view and irvic-dashboard read them.
        if (s.metrics) s.metrics->flush();
        s.publish_live_stats();
        s.last_housekeeping_s = now;
      }
      if (s.checkpoints) s.checkpoints->maybe_checkpoint(now, c.updates);
      if (s.opt.progress && now - s.last_progress_s > rt.progress_interval_s()) s.progress_line();
    }
  } catch (const methods::LearnerGroupError&) {
    // Another rank is gone. Every update rank 0 counted was applied in full
    // (a failed gradient sum leaves the parameters as they were), so its
    // state is a valid checkpoint: the run resumes from there.
    if (s.writer()) {
      try {
        s.final_checkpoint();
      } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
      }
    }
    throw;
  }
  if (s.opt.progress) s.progress_line();
  if (s.writer()) s.final_checkpoint();
  if (s.writer() && c.env_steps >= rt.total_env_steps()) {
    const double elapsed_s = std::round(10 * s.progress->elapsed_s()) / 10;
    s.run_dir->write_done(
        nlohmann::json{{"version", c.version}, {"env_steps", c.env_steps}, {"elapsed_s", elapsed_s}}.dump() + "\n");
  }
  s.actors->shutdown_actors(reason);
  if (s.live_view) {
    s.live_view.reset();
    s.run_dir->clear_live_view();
  }
  spdlog::info("run {} ends: {} ({} env steps, version {})", s.config.name(), reason, c.env_steps, c.version);
  return 0;
}

}  // namespace irvic::learner
