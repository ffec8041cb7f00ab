#include "learner/learner.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include "common/config/run_config.h"
#include "common/env/random.h"
#include "common/env/seed_streams.h"
#include "common/methods/learner_registry.h"
#include "common/methods/method.h"
#include "common/system/clock.h"
#include "common/wire/checkpoint_codec.h"
#include "common/wire/frozen_model_codec.h"
#include "learner/actor_service.h"
#include "learner/batcher.h"
#include "learner/checkpoint_writer.h"
#include "learner/data_parallel/gloo_group.h"
#include "learner/data_parallel/rank_agreement.h"
#include "learner/evaluation_schedule.h"
#include "learner/frozen_models.h"
#include "learner/metrics_log.h"
#include "learner/rate_window.h"
#include "learner/run_directory.h"
#include "learner/training_stats.h"

namespace irvic::learner {
namespace {

std::string human(double v) {
  char buf[32];
  if (v >= 1e6) {
    std::snprintf(buf, sizeof(buf), "%.2fM", v / 1e6);
  } else if (v >= 1e3) {
    std::snprintf(buf, sizeof(buf), "%.1fk", v / 1e3);
  } else {
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  }
  return buf;
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  const long t = static_cast<long>(s);
  if (t >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  }
  return buf;
}

// A skipped update (non-finite loss or gradient) applied nothing. Many in a
// row mean the run cannot go on: it stops with its last good checkpoint
// rather than train on nothing.
constexpr int kMaxSkippedUpdatesInARow = 20;

bool update_skipped(const methods::Metrics& m) {
  const auto it = std::find_if(m.begin(), m.end(), [](const auto& kv) { return kv.first == methods::kUpdateSkipped; });
  return it != m.end() && it->second != 0.0;
}

}  // namespace

struct Learner::State {
  LearnerOptions opt;
  proto::RunConfig& config = opt.config;
  std::unique_ptr<RunDirectory> run_dir;  // first made, last released (its lock)
  std::unique_ptr<CheckpointWriter> checkpoint_writer;  // the writer only; finishes its write before run_dir goes
  std::unique_ptr<GlooGroup> group;       // data-parallel runs only
  std::unique_ptr<methods::LearnerMethod> method;
  std::unique_ptr<ActorService> actors;
  std::unique_ptr<Batcher> batcher;
  std::unique_ptr<MetricsLog> metrics;             // the writer only
  std::unique_ptr<EvaluationSchedule> evaluation;  // the writer of goal-driven runs with evaluation.interval_env_steps
  std::string control_endpoint;
  env::Rng rng{0};

  uint64_t version = 0;
  uint64_t env_steps = 0;
  uint64_t updates = 0;
  uint64_t episodes_elsewhere = 0;  // ended in other data-parallel ranks' batches
  double elapsed_before_s = 0.0;  // from earlier runs of this run dir
  double started_s = 0.0;
  double last_checkpoint_s = 0.0;
  uint64_t last_checkpoint_updates = 0;
  double last_progress_s = 0.0;
  double last_housekeeping_s = 0.0;
  double last_update_end_s = 0.0;
  double last_busy_end_s = 0.0;  // the end of the last update (and its evaluation)
  int skipped_in_a_row = 0;

  EpisodeWindow episode_window{1};
  PolicyLagStats lags;
  RateWindow step_rate, update_rate;
  methods::Metrics last_method_metrics;

  double elapsed() const { return elapsed_before_s + (system::monotonic_s() - started_s); }
  uint64_t episodes() const { return actors->episodes() + episodes_elsewhere; }
  // Checkpoints, metrics, evaluation and the done file: rank 0 of a
  // data-parallel run, or the one learner.
  bool writer() const { return !group || group->rank() == 0; }

  methods::ParameterView current_parameters() const {
    methods::ParameterView p;
    p.version = version;
    p.flat = method->parameters();
    p.size = method->parameter_count();
    p.state = method->actor_state();
    return p;
  }

  double headline_value() const {
    const std::string name = method->headline_metric();
    if (name == "success_rate") return episode_window.success_rate();
    for (const auto& [k, v] : last_method_metrics) {
      if (k == name) return v;
    }
    return NAN;
  }

  void fill_stats(proto::StatsReply* s) const {
    s->set_run_name(config.name());
    s->set_version(version);
    s->set_env_steps(env_steps);
    s->set_total_env_steps(config.runtime().total_env_steps());
    s->set_elapsed_s(elapsed());
    s->set_steps_per_s_10s(step_rate.rate(10));
    s->set_steps_per_s_60s(step_rate.rate(60));
    s->set_updates_per_s_10s(update_rate.rate(10));
    if (!lags.empty()) {
      s->set_policy_lag_min(static_cast<double>(lags.min()));
      s->set_policy_lag_max(static_cast<double>(lags.max()));
      s->set_policy_lag_avg(lags.mean());
    }
    for (const auto& [lag, n] : lags.histogram()) {
      auto* c = s->add_lag_histogram();
      c->set_name(std::to_string(lag));
      c->set_value(n);
    }
    s->set_method_metric_name(method->headline_metric());
    s->set_method_metric(headline_value());
  }

  void note_skipped_update(const methods::Metrics& m, size_t rollouts) {
    if (!update_skipped(m)) {
      skipped_in_a_row = 0;
      return;
    }
    actors->count_dropped("non_finite_update", rollouts);
    spdlog::warn("update {} skipped: its loss or gradient is not finite ({} rollouts dropped)", updates + 1, rollouts);
    if (++skipped_in_a_row >= kMaxSkippedUpdatesInARow) {
      throw std::runtime_error(std::to_string(skipped_in_a_row) +
                               " updates in a row had a non-finite loss or gradient; the run stops, its newest "
                               "checkpoint holds the last good parameters (see the learner log for dropped "
                               "rollouts and irvic-stats for rejected messages)");
    }
  }

  enum class Step { Idle, Updated, Stop };

  // One A2C update when a batch is queued: the batch, the update, the
  // credits for the next rollouts, the metrics row. Data-parallel learners
  // first agree on stopping and on what every rank's batch holds (a rank
  // asked to stop joins without a batch, and then no rank updates); the
  // update sums their gradients.
  Step try_update(bool stop_requested) {
    RolloutQueue& queue = actors->queue();
    // Rollouts sampled too many versions ago are dropped, not trained on.
    if (const int stale = queue.drop_stale(version); stale > 0) {
      actors->count_dropped("stale", static_cast<uint64_t>(stale));
    }
    std::vector<const QueuedRollout*> parts;
    if (!stop_requested) parts = queue.next_batch();
    if (parts.empty() && !stop_requested) return Step::Idle;
    BatchSummary local;
    local.stop = stop_requested;
    for (const QueuedRollout* q : parts) {
      local.envs += q->num_envs;
      const uint64_t lag = version - q->param_version;
      local.lag_sum += static_cast<double>(lag) * q->num_envs;
      lags.add(lag);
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
    note_skipped_update(m, parts.size());
    queue.pop_batch(parts.size());
    ++version;
    ++updates;
    env_steps += static_cast<uint64_t>(envs) * config.a2c().rollout_steps();
    // The next rollouts first: the actors sample while this update is logged.
    actors->set_version(version);
    actors->grant_credits();
    // After the counters: a rank lost in this sum leaves a state that a
    // checkpoint can keep.
    const size_t local_episodes = local.episodes.size();
    const std::vector<rollout::EpisodeRecord> ended =
        group ? combine_after_update(*group, agreed, local, m) : std::move(local.episodes);
    for (const auto& e : ended) episode_window.add(e);
    episodes_elsewhere += ended.size() - local_episodes;
    last_method_metrics = m;
    const double now = system::monotonic_s();
    // Where the time between updates goes: waiting for rollouts vs updating.
    const double wait_ms = last_update_end_s > 0 ? 1e3 * (t_start - last_update_end_s) : 0.0;
    const double update_ms = 1e3 * (t_updated - t_start);
    last_update_end_s = now;
    step_rate.sample(now, env_steps);
    update_rate.sample(now, updates);
    if (!writer()) return Step::Updated;

    MetricRow row{{"version", static_cast<double>(version)},
                  {"env_steps", static_cast<double>(env_steps)},
                  {"elapsed_s", elapsed()},
                  {"steps_per_s", step_rate.rate(10)},
                  {"policy_lag", lag_sum / envs},
                  {"batch_envs", envs},
                  {"episodes", static_cast<double>(episodes())},
                  {"success_rate", episode_window.success_rate()},
                  {"episode_return", episode_window.mean_return()},
                  {"episode_length", episode_window.mean_length()},
                  {"actors", static_cast<double>(actors->actors().size())},
                  {"wait_ms", wait_ms},
                  {"update_ms", update_ms}};
    // Data-parallel: the time this update spent in collectives, waits for
    // slower ranks included.
    if (group) row.emplace_back("collective_ms", 1e3 * (group->collective_s() - collective_before_s));
    row.insert(row.end(), m.begin(), m.end());
    metrics->append(row);
    if (method->checkpoint_requested()) requested_checkpoint();
    std::string why;
    if (method->artifact_improved(&why)) run_dir->write_artifact(checkpoint_data(), why);
    return Step::Updated;
  }

  wire::CheckpointData checkpoint_data() const {
    wire::CheckpointData d;
    d.run_id = run_dir->run_id();
    d.version = version;
    d.env_steps = env_steps;
    d.updates = updates;
    d.episodes = episodes();
    d.dropped_rollouts = actors->dropped_rollouts();
    d.elapsed_s = elapsed();
    d.model_signature = method->model_signature();
    d.parameters.assign(method->parameters(), method->parameters() + method->parameter_count());
    d.method_state = method->checkpoint_state();
    if (evaluation) d.best_by_validation = evaluation->checkpoint_state();
    d.config_text = config::to_text(config);
    const auto st = rng.state();
    for (int i = 0; i < 4; ++i) d.rng_state[i] = st.s[i];
    return d;
  }

  // On this thread (after the periodic write in flight): the final
  // checkpoint, and the one after a lost rank; throws on failure. The
  // metrics go to disk first, so that no row a checkpoint covers is lost.
  void checkpoint() {
    metrics->flush();
    const std::string path = checkpoint_writer->write_now(checkpoint_data());
    last_checkpoint_s = system::monotonic_s();
    last_checkpoint_updates = updates;
    spdlog::info("checkpoint v{} at {} env steps: {}", version, env_steps, path);
  }

  // A snapshot for the writer thread, when there is something new to save
  // and the last one is written. A failed write (a full disk) does not stop
  // training: the older checkpoints stay and the next interval tries again.
  void periodic_checkpoint() {
    if (updates == last_checkpoint_updates || checkpoint_writer->busy()) return;
    wire::CheckpointData snapshot = checkpoint_data();
    metrics->flush();
    if (checkpoint_writer->try_write(snapshot)) {
      last_checkpoint_s = system::monotonic_s();
      last_checkpoint_updates = updates;
    }
  }

  // Due now (the method asked, as options do when K grew, or by updates): it
  // waits for the write in flight, not for its own.
  void requested_checkpoint() {
    checkpoint_writer->wait_idle();
    periodic_checkpoint();
  }

  void resume() {
    std::string path;
    const auto d = run_dir->latest_checkpoint(&path);
    if (!d) return;
    if (d->model_signature != method->model_signature()) {
      throw std::runtime_error("checkpoint " + path +
                               " holds a different model than this config builds; use a new run dir");
    }
    method->restore(d->parameters, d->method_state);
    if (evaluation) evaluation->restore(d->best_by_validation, method->parameter_count());
    version = d->version;
    env_steps = d->env_steps;
    updates = d->updates;
    last_checkpoint_updates = updates;
    actors->restore_counters(d->episodes, d->dropped_rollouts);
    actors->set_version(version);
    elapsed_before_s = d->elapsed_s;
    env::Rng::State st;
    for (int i = 0; i < 4; ++i) st.s[i] = d->rng_state[i];
    rng.set_state(st);
    spdlog::info("resumed from {}: version {}, {} env steps", path, version, env_steps);
  }

  // Rank 0's state (fresh or resumed) to every other rank, which starts
  // from it: the same parameters, optimizer state, counters and clock.
  void share_state() {
    std::string bytes;
    if (group->rank() == 0) bytes = wire::encode_checkpoint(checkpoint_data());
    group->broadcast(bytes, 0);
    if (group->rank() == 0) return;
    const wire::CheckpointData d = wire::decode_checkpoint(bytes);
    require_same_run(config, config::parse_run_config(d.config_text, "rank 0's config"), group->rank());
    if (d.model_signature != method->model_signature()) {
      throw std::runtime_error("data-parallel learner " + std::to_string(group->rank()) +
                               ": rank 0 trains a different model than this config builds");
    }
    method->restore(d.parameters, d.method_state);
    version = d.version;
    env_steps = d.env_steps;
    updates = d.updates;
    actors->set_version(version);
    elapsed_before_s = d.elapsed_s;
    spdlog::info("data-parallel learner {} of {} starts from rank 0's state: version {}, {} env steps",
                 group->rank(), group->world_size(), version, env_steps);
  }

  void progress_line() {
    const double rate = step_rate.rate(10);
    const double total = static_cast<double>(config.runtime().total_env_steps());
    const double remaining = total - static_cast<double>(env_steps);
    std::printf("[%s] v%llu | %s/%s steps (%.1f%%) | %s steps/s | %.1f upd/s | lag %.2f | %s %.3f | return %.3f | "
                "%zu actors | ETA %s\n",
                config.name().c_str(), static_cast<unsigned long long>(version), human(env_steps).c_str(),
                human(total).c_str(), 100.0 * env_steps / total, human(rate).c_str(), update_rate.rate(10),
                lags.mean(), method->headline_metric().c_str(), headline_value(), episode_window.mean_return(),
                actors->actors().size(), duration(rate > 0 ? remaining / rate : NAN).c_str());
    std::fflush(stdout);
    last_progress_s = system::monotonic_s();
  }
};

Learner::Learner(LearnerOptions options) : s_(std::make_unique<State>()) {
  s_->opt = std::move(options);
  config::validate(s_->config);
}

Learner::~Learner() = default;

std::string Learner::start() {
  State& s = *s_;
  s.run_dir = std::make_unique<RunDirectory>(s.opt.run_dir);
  s.rng.seed_with(env::seed_streams::learner(s.config.seed()));
  s.episode_window = EpisodeWindow(s.config.runtime().episode_window());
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
  auto fields = rollout::common_fields(config::env_spec(s.config).view_size);
  for (auto& f : s.method->extra_fields()) fields.push_back(f);
  s.batcher = std::make_unique<Batcher>(fields, s.config.a2c().rollout_steps(), config::env_spec(s.config).view_size);
  ActorService::require_rollouts_fit(s.config, s.run_dir->run_id(), fields);
  if (s.writer()) s.evaluation = EvaluationSchedule::make(s.config, s.run_dir->path(), [&s] { return s.elapsed(); });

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
  s.actors->on_stats([&s](proto::StatsReply* r) { s.fill_stats(r); });

  if (s.writer()) {
    s.resume();
    s.checkpoint_writer = std::make_unique<CheckpointWriter>(*s.run_dir, s.config.runtime().keep_checkpoints());
  }
  if (s.group) s.share_state();
  // Only after the resume check: a refused start must leave the run's config as it was.
  s.run_dir->save_config(s.config);
  s.actors->start_shared_parameters();
  if (s.writer()) {
    s.metrics = std::make_unique<MetricsLog>(s.run_dir->path(), s.version);
    if (const size_t cut = s.metrics->dropped_rows(); cut > 0) {
      spdlog::warn("metrics.csv: cut {} rows after v{}, the work since that checkpoint that this resume redoes",
                   cut, s.version);
    }
  }
  if (s.evaluation) s.evaluation->start_at(s.env_steps);
  if (s.writer() && s.env_steps < s.config.runtime().total_env_steps()) s.run_dir->clear_done();

  s.control_endpoint = s.actors->bind(s.config.runtime().learner_url());
  s.run_dir->write_endpoint(s.control_endpoint);
  spdlog::info("learner of run {} ({}) listening on {}", s.config.name(), s.run_dir->run_id(), s.control_endpoint);
  return s.control_endpoint;
}

int Learner::run() {
  State& s = *s_;
  if (!s.actors) start();
  s.started_s = system::monotonic_s();
  s.last_progress_s = s.last_housekeeping_s = s.last_busy_end_s = s.started_s;
  // The first checkpoint comes right after the first update of this start.
  s.last_checkpoint_s = s.started_s - s.config.runtime().checkpoint_interval_s();
  s.step_rate.sample(s.started_s, s.env_steps);
  s.update_rate.sample(s.started_s, s.updates);
  const auto& rt = s.config.runtime();
  std::string reason = "stopped";
  try {
    while (true) {
      const bool stop_requested = s.opt.stop && s.opt.stop->load();
      if (stop_requested && !s.group) {
        reason = "the learner was stopped";
        break;
      }
      if (s.env_steps >= rt.total_env_steps()) {
        reason = "the step budget is reached";
        if (s.evaluation) s.evaluation->final_test(s.current_parameters(), s.env_steps);
        break;
      }
      s.actors->poll(s.actors->queue().ready() || stop_requested ? 0 : 20);
      const State::Step step = s.try_update(stop_requested);
      if (step == State::Step::Stop) {
        reason = "a learner of the data-parallel run was stopped";
        break;
      }
      if (step == State::Step::Updated) {
        if (s.evaluation) s.evaluation->maybe_validate(s.current_parameters(), s.env_steps);
        s.last_busy_end_s = system::monotonic_s();
      }
      s.actors->grant_credits();

      const double now = system::monotonic_s();
      if (now - s.last_housekeeping_s > 0.5) {
        s.actors->housekeeping(now, now - s.last_busy_end_s);
        s.last_housekeeping_s = now;
      }
      // By updates: at every multiple of the interval, waiting for the write
      // in flight, so that a kill redoes at most that many.
      const uint64_t every = rt.checkpoint_interval_updates();
      const bool updates_due = every > 0 && s.updates / every > s.last_checkpoint_updates / every;
      if (s.writer() && updates_due) {
        s.requested_checkpoint();
      } else if (s.writer() && now - s.last_checkpoint_s >= rt.checkpoint_interval_s()) {
        s.periodic_checkpoint();
      }
      if (s.opt.progress && now - s.last_progress_s > rt.progress_interval_s()) s.progress_line();
    }
  } catch (const methods::LearnerGroupError&) {
    // Another rank is gone. Every update rank 0 counted was applied in full
    // (a failed gradient sum leaves the parameters as they were), so its
    // state is a valid checkpoint: the run resumes from there.
    if (s.writer()) {
      try {
        s.checkpoint();
      } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
      }
    }
    throw;
  }
  if (s.opt.progress) s.progress_line();
  if (s.writer()) s.checkpoint();
  if (s.writer() && s.env_steps >= rt.total_env_steps()) {
    const double elapsed_s = std::round(10 * s.elapsed()) / 10;
    s.run_dir->write_done(
        nlohmann::json{{"version", s.version}, {"env_steps", s.env_steps}, {"elapsed_s", elapsed_s}}.dump() + "\n");
  }
  s.actors->shutdown_actors(reason);
  spdlog::info("run {} ends: {} ({} env steps, version {})", s.config.name(), reason, s.env_steps, s.version);
  return 0;
}

}  // namespace irvic::learner
