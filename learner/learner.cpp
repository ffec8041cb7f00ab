#include "learner/learner.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <tuple>

#include "common/config/run_config.h"
#include "common/env/random.h"
#include "common/methods/method.h"
#include "common/net/shared_parameters.h"
#include "common/net/sockets.h"
#include "common/wire/envelope.h"
#include "common/wire/frozen_model_codec.h"
#include "common/wire/parameters_codec.h"
#include "common/wire/rollout_codec.h"
#include "learner/actor_registry.h"
#include "learner/batcher.h"
#include "learner/checkpoints.h"
#include "learner/evaluator.h"
#include "learner/frozen_models.h"
#include "learner/metrics_log.h"
#include "learner/rate_window.h"
#include "learner/run_dir_lock.h"

namespace irvic::learner {
namespace fs = std::filesystem;
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

uint64_t random_u64() {
  std::random_device rd;
  return (static_cast<uint64_t>(rd()) << 32) ^ rd();
}

std::string fresh_run_id() {
  std::random_device rd;
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%08x%08x", rd(), rd());
  return buf;
}

std::string read_or_create_run_id(const std::string& run_dir) {
  const std::string path = run_dir + "/run_id";
  std::ifstream in(path);
  std::string id;
  if (in && std::getline(in, id) && !id.empty()) return id;
  id = fresh_run_id();
  std::ofstream(path) << id << "\n";
  return id;
}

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

}  // namespace

// A credit is reclaimed after 10x its actor's usual rollout time, never
// sooner than this, and only once the learner itself has waited this long
// with nothing to do (its own evaluations and updates delay rollouts too).
constexpr double kMinCreditDeadline_s = 5.0;
// Before an actor's first rollout (its envs are still being built): the deadline.
constexpr double kFirstCreditDeadline_s = 10.0;
// Actors one learner admits: bounds the registry and the per-peer socket queues.
constexpr size_t kMaxActors = 1024;

struct Learner::State {
  LearnerOptions opt;
  std::unique_ptr<RunDirLock> lock;  // first taken, last released
  proto::RunConfig& config = opt.config;
  std::string run_id;
  uint64_t incarnation = 0;
  std::unique_ptr<methods::LearnerMethod> method;
  std::unique_ptr<net::ControlServer> server;
  std::string control_endpoint;
  ActorRegistry actors;
  std::deque<QueuedRollout> queue;
  int queued_envs = 0;
  std::unique_ptr<Batcher> batcher;
  std::unique_ptr<MetricsLog> metrics;
  env::Rng rng{0};

  uint64_t version = 0;
  uint64_t env_steps = 0;
  uint64_t updates = 0;
  uint64_t episodes = 0;
  uint64_t dropped_rollouts = 0;
  double elapsed_before_s = 0.0;  // from earlier runs of this run dir
  double started_s = 0.0;
  double last_checkpoint_s = 0.0;
  double last_progress_s = 0.0;
  double last_expire_s = 0.0;
  double last_update_end_s = 0.0;
  double last_busy_end_s = 0.0;  // the end of the last update (and its evaluation)
  std::optional<proto::FrozenModel> frozen_model;  // served with every welcome
  // A parameter message serialized once per version.
  struct VersionedMessage {
    std::string bytes;
    uint64_t version = 0;
  };
  VersionedMessage params_message;  // with the values
  VersionedMessage notice_message;  // values in `shared`
  // Same-host actors' parameters (runtime.shared_memory_parameters).
  std::unique_ptr<net::SharedParameterWriter> shared;
  int next_credit_actor = 0;

  std::map<std::string, uint64_t> dropped;   // used-to-be-valid input discarded (stale, queue_full)
  std::map<std::string, uint64_t> rejected;  // invalid input
  std::deque<rollout::EpisodeRecord> episode_window;
  std::deque<uint64_t> recent_lags;
  std::map<uint64_t, uint64_t> lag_histogram;
  RateWindow step_rate, update_rate, bytes_in_rate, bytes_out_rate;
  methods::Metrics last_method_metrics;
  proto::Envelope inbox;
  bool stopping_for_budget = false;

  // Held-out evaluation (goal-driven runs with evaluation.interval_env_steps).
  std::unique_ptr<Evaluator> validator, tester;
  uint64_t next_validation_steps = 0;
  struct BestByValidation {
    bool have = false;
    uint64_t version = 0, env_steps = 0;
    EvaluationResult validation;
    std::vector<float> parameters;
  } best;

  double elapsed() const { return elapsed_before_s + (now_s() - started_s); }
  int batch_envs() const { return config.a2c().batch_envs(); }

  void reject(const std::string& peer, const std::string& counter, const std::string& reason) {
    ++rejected[counter];
    if (peer.empty()) return;
    proto::Envelope e = wire::make_envelope(run_id);
    e.mutable_reject()->set_reason(reason);
    server->send(peer, wire::encode_envelope(e));
  }

  void send(const std::string& peer, proto::Envelope& e) {
    e.set_protocol_version(wire::kProtocolVersion);
    e.set_run_id(run_id);
    server->send(peer, wire::encode_envelope(e));
  }

  void fill_parameters(proto::Parameters* p, bool values_in_shared_memory = false) {
    std::vector<wire::NamedFloats> state;
    const auto arrays = method->actor_state();
    for (const auto& a : arrays) state.push_back({a.name, a.shape, a.values.data(), a.values.size()});
    if (values_in_shared_memory) {
      wire::encode_parameter_notice(p, version, method->model_signature(), state);
    } else {
      wire::encode_parameters(p, version, method->model_signature(), method->parameters(), method->parameter_count(),
                              state);
    }
    p->set_learner_incarnation(incarnation);
  }

  // The current version as a message: with the values, or for an actor that
  // reads the shared segment, a notice (the values written there once).
  const std::string& parameters_message(bool values_in_shared_memory) {
    VersionedMessage& m = values_in_shared_memory ? notice_message : params_message;
    if (m.version != version || m.bytes.empty()) {
      if (values_in_shared_memory) shared->publish(version, method->parameters());
      proto::Envelope e = wire::make_envelope(run_id);
      fill_parameters(e.mutable_parameters(), values_in_shared_memory);
      m.bytes = wire::encode_envelope(e);
      m.version = version;
    }
    return m.bytes;
  }

  void start_shared_parameters() {
    if (!config.runtime().shared_memory_parameters()) return;
    if (const int stale = net::remove_stale_shared_parameters(run_id); stale > 0) {
      spdlog::info("removed {} shared-memory segment(s) left by earlier learners of this run", stale);
    }
    try {
      shared = std::make_unique<net::SharedParameterWriter>(net::shared_parameters_name(run_id, incarnation),
                                                            random_u64(), method->parameter_count(),
                                                            config.runtime().max_policy_lag() + 2);
    } catch (const std::exception& e) {
      spdlog::warn("{}; actors on this host get parameters over the socket", e.what());
    }
  }

  void on_hello(const net::Received& msg, const proto::Hello& h) {
    if (!inbox.run_id().empty() && inbox.run_id() != run_id) {
      reject(msg.peer, "wrong_run_id", "fatal: this learner runs " + run_id + ", not " + inbox.run_id());
      return;
    }
    const int envs = h.num_envs() > 0 ? h.num_envs() : config.runtime().envs_per_actor();
    if (envs > config::kMaxEnvsPerActor) {
      reject(msg.peer, "bad_hello", "fatal: too many envs in one actor (" + std::to_string(envs) + " > " +
                                        std::to_string(config::kMaxEnvsPerActor) + ")");
      return;
    }
    // A hello repeated within a second by the same incarnation on the same
    // socket (an actor re-sends until welcomed) gets no second welcome: each
    // welcome carries the parameters, and a flood of them would pile up in
    // the socket's queue to that peer.
    const ActorRecord* known = actors.by_peer(msg.peer);
    if (known && known->incarnation == h.actor_incarnation() && now_s() - known->welcomed_s < 1.0) {
      ++rejected["repeated_hello"];
      return;
    }
    if (!known && actors.size() >= kMaxActors) {
      reject(msg.peer, "too_many_actors",
             "fatal: this learner has its maximum of " + std::to_string(kMaxActors) + " actors");
      return;
    }
    bool replaced = false;
    ActorRecord& a =
        actors.admit(h.actor_id(), h.actor_incarnation(), msg.peer, envs, h.hostname(), h.pid(), now_s(), &replaced);
    proto::Envelope e;
    auto* w = e.mutable_welcome();
    w->set_actor_id(a.id);
    w->set_actor_incarnation(a.incarnation);
    *w->mutable_config() = config;
    fill_parameters(w->mutable_parameters());
    w->set_learner_incarnation(incarnation);
    if (frozen_model) *w->mutable_frozen_model() = *frozen_model;
    if (shared) {
      auto* sp = w->mutable_shared_parameters();
      sp->set_name(shared->name());
      sp->set_token(shared->token());
      sp->set_floats(shared->floats());
    }
    send(msg.peer, e);
    a.welcomed_s = now_s();
    a.sent_version = version;
    a.reads_shared_parameters = false;  // until its heartbeat says it opened the segment
    spdlog::info("actor {} joined from {} (pid {}, {} envs){}", a.id, a.hostname, a.pid, a.num_envs,
                 replaced ? ", replacing its previous incarnation" : "");
  }

  void on_rollout(const net::Received& msg) {
    const proto::Rollout& header = inbox.rollout();
    ActorRecord* a = actors.by_peer(msg.peer);
    if (!a || a->id != header.actor_id() || a->incarnation != header.actor_incarnation()) {
      reject(msg.peer, "unknown_actor", "unknown actor: say hello");
      return;
    }
    a->last_heard_s = now_s();
    actors.answered(*a, a->last_heard_s);
    if (header.param_version() > version) {
      reject("", "future_version", "");
      return;
    }
    // The queue owns the decoded message; the validated view points into it.
    QueuedRollout q;
    q.message = std::make_unique<proto::Envelope>();
    q.message->Swap(&inbox);
    const proto::Rollout& r = q.message->rollout();
    try {
      q.view = wire::validate_rollout(r, batcher->specs(), config.a2c().rollout_steps(), a->num_envs);
    } catch (const wire::WireError& e) {
      ++rejected[e.reason()];
      spdlog::warn("dropped a rollout from actor {}: {}", a->id, printable_peer_string(e.what(), 512));
      return;
    }
    const int capacity = (config.runtime().max_policy_lag() + 2) * batch_envs() + 4096;
    if (queued_envs + r.num_envs() > capacity) {
      ++dropped["queue_full"];
      ++dropped_rollouts;
      return;
    }
    q.actor_id = a->id;
    q.param_version = r.param_version();
    q.sequence = r.sequence();
    q.num_envs = r.num_envs();
    ++a->rollouts;
    // Counted from what arrives, not from heartbeats: a rate from the first second on.
    a->env_steps += static_cast<uint64_t>(r.num_envs()) * config.a2c().rollout_steps();
    a->rate.sample(a->last_heard_s, a->env_steps);
    for (const auto& ep : r.episodes()) {
      episode_window.push_back({ep.episode_return(), ep.length(), ep.success()});
      ++episodes;
    }
    while (static_cast<int>(episode_window.size()) > config.runtime().episode_window()) episode_window.pop_front();
    queued_envs += q.num_envs;
    queue.push_back(std::move(q));
  }

  void on_heartbeat(const net::Received& msg, const proto::Heartbeat& h) {
    ActorRecord* a = actors.by_peer(msg.peer);
    if (!a || a->id != h.actor_id() || a->incarnation != h.actor_incarnation()) {
      reject(msg.peer, "unknown_actor", "unknown actor: say hello");
      return;
    }
    a->last_heard_s = now_s();
    a->reads_shared_parameters = shared && h.shared_parameters_token() == shared->token();
    proto::Envelope e;
    *e.mutable_heartbeat() = h;
    send(msg.peer, e);
  }

  void on_stats_request(const net::Received& msg) {
    proto::Envelope e;
    auto* s = e.mutable_stats_reply();
    s->set_run_name(config.name());
    s->set_version(version);
    s->set_env_steps(env_steps);
    s->set_total_env_steps(config.runtime().total_env_steps());
    s->set_elapsed_s(elapsed());
    s->set_steps_per_s_10s(step_rate.rate(10));
    s->set_steps_per_s_60s(step_rate.rate(60));
    s->set_updates_per_s_10s(update_rate.rate(10));
    if (!recent_lags.empty()) {
      uint64_t lo = UINT64_MAX, hi = 0, sum = 0;
      for (uint64_t l : recent_lags) {
        lo = std::min(lo, l);
        hi = std::max(hi, l);
        sum += l;
      }
      s->set_policy_lag_min(static_cast<double>(lo));
      s->set_policy_lag_max(static_cast<double>(hi));
      s->set_policy_lag_avg(static_cast<double>(sum) / recent_lags.size());
    }
    for (const auto& [lag, n] : lag_histogram) {
      auto* c = s->add_lag_histogram();
      c->set_name(std::to_string(lag));
      c->set_value(n);
    }
    s->set_queue_depth(static_cast<uint32_t>(queue.size()));
    s->set_queue_capacity(static_cast<uint32_t>((config.runtime().max_policy_lag() + 1) * batch_envs()));
    for (const auto& [k, v] : dropped) {
      auto* c = s->add_dropped();
      c->set_name(k);
      c->set_value(v);
    }
    auto rejected_now = rejected;
    const net::RefusedConnections refused = server->refused();
    if (refused.unauthorized_key) rejected_now["unauthorized_key"] = refused.unauthorized_key;
    if (refused.failed_handshake) rejected_now["failed_handshake"] = refused.failed_handshake;
    for (const auto& [k, v] : rejected_now) {
      auto* c = s->add_rejected();
      c->set_name(k);
      c->set_value(v);
    }
    s->set_bytes_in_per_s(bytes_in_rate.rate(10));
    s->set_bytes_out_per_s(bytes_out_rate.rate(10));
    const double now = now_s();
    for (const auto& [id, a] : actors.all()) {
      auto* as = s->add_actors();
      as->set_actor_id(id);
      as->set_hostname(a.hostname);
      as->set_pid(a.pid);
      as->set_num_envs(a.num_envs);
      as->set_env_steps(a.env_steps);
      as->set_steps_per_s_10s(a.rate.rate(10));
      as->set_steps_per_s_60s(a.rate.rate(60));
      as->set_heartbeat_age_s(now - a.last_heard_s);
      as->set_rollouts(a.rollouts);
      as->set_credits_outstanding(a.credits);
      as->set_shared_memory_parameters(a.reads_shared_parameters);
    }
    s->set_method_metric_name(method->headline_metric());
    s->set_method_metric(headline_value());
    send(msg.peer, e);
  }

  double success_rate() const {
    if (episode_window.empty()) return NAN;
    double n = 0;
    for (const auto& e : episode_window) n += e.success;
    return n / episode_window.size();
  }
  double mean_return() const {
    if (episode_window.empty()) return NAN;
    double sum = 0;
    for (const auto& e : episode_window) sum += e.episode_return;
    return sum / episode_window.size();
  }
  double mean_length() const {
    if (episode_window.empty()) return NAN;
    double sum = 0;
    for (const auto& e : episode_window) sum += e.length;
    return sum / episode_window.size();
  }
  double headline_value() const {
    const std::string name = method->headline_metric();
    if (name == "success_rate") return success_rate();
    for (const auto& [k, v] : last_method_metrics) {
      if (k == name) return v;
    }
    return NAN;
  }

  void handle(const net::Received& msg) {
    if (msg.size > config.runtime().max_message_bytes()) {
      reject("", "oversized", "");
      return;
    }
    const auto status = wire::decode_envelope(msg.data, msg.size, "", &inbox);
    if (status != wire::DecodeStatus::Ok) {
      reject("", wire::decode_status_name(status), "");
      return;
    }
    if (inbox.payload_case() == proto::Envelope::kHello) {
      on_hello(msg, inbox.hello());
      return;
    }
    if (inbox.payload_case() == proto::Envelope::kStatsRequest) {
      on_stats_request(msg);
      return;
    }
    if (inbox.run_id() != run_id) {
      reject(msg.peer, "wrong_run_id", "unknown actor: wrong run id");
      return;
    }
    switch (inbox.payload_case()) {
      case proto::Envelope::kRollout:
        on_rollout(msg);
        break;
      case proto::Envelope::kHeartbeat:
        on_heartbeat(msg, inbox.heartbeat());
        break;
      default:
        reject("", "unexpected_message", "");
    }
  }

  void grant_credits() {
    if (static_cast<int>(actors.size()) < config.runtime().min_actors()) return;
    const int target = (1 + config.runtime().max_policy_lag()) * batch_envs();
    int pipeline = queued_envs;
    for (const auto& [id, a] : actors.all()) pipeline += static_cast<int>(a.credits) * a.num_envs;
    const uint32_t per_actor = static_cast<uint32_t>(config.runtime().credits_per_actor());
    while (pipeline < target && !actors.all().empty()) {
      // Round-robin over actors with room for another credit (an actor that
      // owes the rollout of a reclaimed credit gets none until it answers).
      ActorRecord* pick = nullptr;
      auto it = actors.all().lower_bound(next_credit_actor);
      for (size_t n = 0; n < actors.all().size(); ++n, ++it) {
        if (it == actors.all().end()) it = actors.all().begin();
        if (it->second.credits < per_actor && it->second.reclaimed_unanswered == 0) {
          pick = &it->second;
          break;
        }
      }
      if (!pick) break;
      actors.granted(*pick, now_s());
      next_credit_actor = pick->id + 1;
      pipeline += pick->num_envs;
      // Each version reaches each actor once, just before the credit that uses it.
      if (pick->sent_version < version) {
        server->send(pick->peer, parameters_message(pick->reads_shared_parameters));
        pick->sent_version = version;
      }
      proto::Envelope e;
      auto* c = e.mutable_credit();
      c->set_count(1);
      c->set_min_version(version);
      c->set_learner_version(version);
      send(pick->peer, e);
    }
  }

  // A skipped update (non-finite loss or gradient) applied nothing; its
  // rollouts count as dropped. Many in a row mean the run cannot go on: it
  // stops with its last good checkpoint rather than train on nothing.
  static constexpr int kMaxSkippedUpdatesInARow = 20;
  void note_skipped_update(const methods::Metrics& m, size_t rollouts) {
    const auto it = std::find_if(m.begin(), m.end(), [](const auto& kv) { return kv.first == methods::kUpdateSkipped; });
    if (it == m.end() || it->second == 0.0) {
      skipped_in_a_row = 0;
      return;
    }
    dropped["non_finite_update"] += rollouts;
    dropped_rollouts += rollouts;
    spdlog::warn("update {} skipped: its loss or gradient is not finite ({} rollouts dropped)", updates + 1, rollouts);
    if (++skipped_in_a_row >= kMaxSkippedUpdatesInARow) {
      throw std::runtime_error(std::to_string(skipped_in_a_row) +
                               " updates in a row had a non-finite loss or gradient; the run stops, its newest "
                               "checkpoint holds the last good parameters (see the learner log for dropped "
                               "rollouts and irvic-stats for rejected messages)");
    }
  }
  int skipped_in_a_row = 0;

  bool try_update() {
    // Rollouts sampled too many versions ago are dropped, not trained on.
    while (!queue.empty() && version - queue.front().param_version >
                                 static_cast<uint64_t>(config.runtime().max_policy_lag())) {
      queued_envs -= queue.front().num_envs;
      queue.pop_front();
      ++dropped["stale"];
      ++dropped_rollouts;
    }
    if (queued_envs < batch_envs()) return false;
    std::vector<const QueuedRollout*> parts;
    int envs = 0;
    double lag_sum = 0;
    for (const auto& q : queue) {
      parts.push_back(&q);
      envs += q.num_envs;
      const uint64_t lag = version - q.param_version;
      lag_sum += static_cast<double>(lag) * q.num_envs;
      recent_lags.push_back(lag);
      ++lag_histogram[lag];
      if (envs >= batch_envs()) break;
    }
    while (recent_lags.size() > 200) recent_lags.pop_front();
    // Arrival order is timing; the batch order must not be.
    std::sort(parts.begin(), parts.end(), [](const QueuedRollout* a, const QueuedRollout* b) {
      return std::tie(a->param_version, a->actor_id, a->sequence) < std::tie(b->param_version, b->actor_id, b->sequence);
    });
    const double t_start = now_s();
    const methods::Batch& batch = batcher->assemble(parts);
    const methods::Metrics m = method->update(batch);
    const double t_updated = now_s();
    note_skipped_update(m, parts.size());
    for (size_t i = 0; i < parts.size(); ++i) {
      queued_envs -= queue.front().num_envs;
      queue.pop_front();
    }
    ++version;
    ++updates;
    env_steps += static_cast<uint64_t>(envs) * config.a2c().rollout_steps();
    // The next rollouts first: the actors sample while this update is logged.
    grant_credits();
    last_method_metrics = m;
    const double now = now_s();
    // Where the time between updates goes: waiting for rollouts vs updating.
    const double wait_ms = last_update_end_s > 0 ? 1e3 * (t_start - last_update_end_s) : 0.0;
    const double update_ms = 1e3 * (t_updated - t_start);
    last_update_end_s = now;
    step_rate.sample(now, env_steps);
    update_rate.sample(now, updates);

    MetricRow row{{"version", static_cast<double>(version)},
                  {"env_steps", static_cast<double>(env_steps)},
                  {"elapsed_s", elapsed()},
                  {"steps_per_s", step_rate.rate(10)},
                  {"policy_lag", lag_sum / envs},
                  {"batch_envs", static_cast<double>(envs)},
                  {"episodes", static_cast<double>(episodes)},
                  {"success_rate", success_rate()},
                  {"episode_return", mean_return()},
                  {"episode_length", mean_length()},
                  {"actors", static_cast<double>(actors.size())},
                  {"wait_ms", wait_ms},
                  {"update_ms", update_ms}};
    row.insert(row.end(), m.begin(), m.end());
    metrics->append(row);
    if (method->checkpoint_requested()) checkpoint();
    std::string why;
    if (method->artifact_improved(&why)) write_artifact(why);
    return true;
  }

  methods::ParameterView view_of(const float* flat, uint64_t v) const {
    methods::ParameterView p;
    p.version = v;
    p.flat = flat;
    p.size = method->parameter_count();
    p.state = method->actor_state();
    return p;
  }

  void append_evaluation(const std::string& split, const std::string& parameters, uint64_t v, uint64_t steps,
                         const EvaluationResult& r) {
    const std::string path = opt.run_dir + "/evaluation.csv";
    const bool fresh = !fs::exists(path);
    std::ofstream f(path, std::ios::app);
    if (fresh) f << "env_steps,version,split,parameters,episodes,success_rate,average_return,episode_length,elapsed_s,rooms_reached\n";
    f << steps << ',' << v << ',' << split << ',' << parameters << ',' << r.episodes << ',' << r.success_rate << ','
      << r.average_return << ',' << r.episode_length << ',' << elapsed() << ',' << r.rooms_reached << '\n';
  }

  void maybe_validate() {
    if (!validator || env_steps < next_validation_steps) return;
    const uint64_t interval = config.evaluation().interval_env_steps();
    next_validation_steps = (env_steps / interval + 1) * interval;
    const EvaluationResult r = validator->run(view_of(method->parameters(), version), env::mix_seed(config.seed(), env_steps));
    append_evaluation("validation", "current", version, env_steps, r);
    spdlog::info("validation at {} env steps (v{}): success {:.3f}, return {:.3f}, rooms reached {:.2f} over {} episodes",
                 env_steps, version, r.success_rate, r.average_return, r.rooms_reached, r.episodes);
    if (!best.have || r.average_return > best.validation.average_return) {
      best.have = true;
      best.version = version;
      best.env_steps = env_steps;
      best.validation = r;
      best.parameters.assign(method->parameters(), method->parameters() + method->parameter_count());
    }
  }

  // At the end of the budget: the final and the best-by-validation parameters
  // on the test layouts, into evaluation.csv and evaluation.json.
  void final_test() {
    if (!tester) return;
    const uint64_t seed = final_test_seed(config);
    const EvaluationResult final_r = tester->run(view_of(method->parameters(), version), seed);
    append_evaluation("test", "final", version, env_steps, final_r);
    auto result_json = [](const EvaluationResult& r) {
      std::ostringstream o;
      o << "{\"episodes\": " << r.episodes << ", \"success_rate\": " << r.success_rate
        << ", \"average_return\": " << r.average_return << ", \"episode_length\": " << r.episode_length
        << ", \"rooms_reached\": " << r.rooms_reached << "}";
      return o.str();
    };
    std::ostringstream json;
    json << "{\"run\": \"" << config.name() << "\", \"env_steps\": " << env_steps << ", \"elapsed_s\": " << elapsed()
         << ", \"final\": {\"version\": " << version << ", \"test\": " << result_json(final_r) << "}";
    if (best.have) {
      const EvaluationResult best_r = tester->run(view_of(best.parameters.data(), best.version), seed);
      append_evaluation("test", "best_validation", best.version, best.env_steps, best_r);
      json << ", \"best\": {\"version\": " << best.version << ", \"env_steps\": " << best.env_steps
           << ", \"validation\": " << result_json(best.validation) << ", \"test\": " << result_json(best_r) << "}";
    }
    json << "}\n";
    const std::string path = opt.run_dir + "/evaluation.json";
    std::ofstream(path + ".tmp") << json.str();
    fs::rename(path + ".tmp", path);
    spdlog::info("test: final success {:.3f}, return {:.3f}; written to {}", final_r.success_rate,
                 final_r.average_return, path);
  }

  wire::CheckpointData checkpoint_data() const {
    wire::CheckpointData d;
    d.run_id = run_id;
    d.version = version;
    d.env_steps = env_steps;
    d.updates = updates;
    d.episodes = episodes;
    d.dropped_rollouts = dropped_rollouts;
    d.elapsed_s = elapsed();
    d.model_signature = method->model_signature();
    d.parameters.assign(method->parameters(), method->parameters() + method->parameter_count());
    d.method_state = method->checkpoint_state();
    if (best.have) {
      std::vector<float> b;
      rollout::append_count(best.version, b);
      rollout::append_count(best.env_steps, b);
      b.push_back(static_cast<float>(best.validation.episodes));
      b.push_back(static_cast<float>(best.validation.success_rate));
      b.push_back(static_cast<float>(best.validation.average_return));
      b.push_back(static_cast<float>(best.validation.episode_length));
      b.push_back(static_cast<float>(best.validation.rooms_reached));
      d.method_state.push_back({"evaluation.best", {static_cast<int64_t>(b.size())}, b});
      d.method_state.push_back({"evaluation.best_parameters", {static_cast<int64_t>(best.parameters.size())}, best.parameters});
    }
    d.config_text = config::to_text(config);
    const auto st = rng.state();
    for (int i = 0; i < 4; ++i) d.rng_state[i] = st.s[i];
    return d;
  }

  // Non-finite parameters would replace a good checkpoint (or artifact) with
  // one nothing can resume or transfer from.
  wire::CheckpointData finite_checkpoint_data(const std::string& what) const {
    wire::CheckpointData data = checkpoint_data();
    if (!std::all_of(data.parameters.begin(), data.parameters.end(), [](float v) { return std::isfinite(v); })) {
      throw std::runtime_error("not writing " + what + " v" + std::to_string(version) +
                               ": its parameters are not finite; the ones before it are kept");
    }
    return data;
  }

  void checkpoint() {
    const wire::CheckpointData data = finite_checkpoint_data("checkpoint");
    const std::string path = write_checkpoint(opt.run_dir + "/checkpoints", data, config.runtime().keep_checkpoints());
    metrics->flush();
    last_checkpoint_s = now_s();
    spdlog::info("checkpoint v{} at {} env steps: {}", version, env_steps, path);
  }

  // A failed periodic checkpoint (a full disk) does not stop training: the
  // older checkpoints stay, the next interval tries again, and the final
  // checkpoint's failure ends the run with the cause.
  void periodic_checkpoint() {
    try {
      checkpoint();
    } catch (const std::exception& e) {
      last_checkpoint_s = now_s();
      spdlog::error("{}; training goes on from v{}, the checkpoints before it are kept; free space under {}",
                    e.what(), version, opt.run_dir);
    }
  }

  // The best parameters so far for transfer: <run dir>/artifact/{ckpt-<version>.pb,artifact.json}.
  void write_artifact(const std::string& description) {
    const std::string dir = opt.run_dir + "/artifact";
    write_checkpoint(dir, finite_checkpoint_data("transfer artifact"), 1);
    const std::string json = dir + "/artifact.json";
    {
      std::ofstream f(json + ".tmp");
      f << "{\"version\": " << version << ", \"env_steps\": " << env_steps << ", \"method\": " << description
        << "}\n";
    }
    fs::rename(json + ".tmp", json);
    spdlog::info("transfer artifact v{}: {}", version, description);
  }

  // A limit under one rollout of runtime.envs_per_actor envs would drop every
  // rollout, and the run would wait for ever: refuse it at start.
  void require_rollouts_fit(const std::vector<rollout::FieldSpec>& specs) {
    const rollout::Rollout r(specs, config.a2c().rollout_steps(), config.runtime().envs_per_actor());
    proto::Envelope e = wire::make_envelope(run_id);
    wire::encode_rollout(r, e.mutable_rollout());
    const size_t bytes = wire::encode_envelope(e).size() + 64;  // ids and sequence numbers
    if (bytes > config.runtime().max_message_bytes()) {
      throw std::runtime_error("runtime.max_message_bytes = " + std::to_string(config.runtime().max_message_bytes()) +
                               " is under one rollout of runtime.envs_per_actor = " +
                               std::to_string(config.runtime().envs_per_actor()) + " envs (" +
                               std::to_string(bytes) + " bytes): every rollout would be dropped; raise it to at least " +
                               std::to_string(bytes));
    }
  }

  void resume() {
    std::string path;
    const auto d = load_latest_checkpoint(opt.run_dir + "/checkpoints", &path);
    if (!d) return;
    if (d->model_signature != method->model_signature()) {
      throw std::runtime_error("checkpoint " + path +
                               " holds a different model than this config builds; use a new run dir");
    }
    method->restore(d->parameters, d->method_state);
    for (const auto& a : d->method_state) {
      // 8 values before rooms_reached was recorded, 9 since.
      if (a.name == "evaluation.best" && (a.values.size() == 8 || a.values.size() == 9)) {
        const auto& b = a.values;
        best.have = true;
        best.version = rollout::read_count(&b[0]);
        best.env_steps = rollout::read_count(&b[2]);
        best.validation = {static_cast<int>(b[4]), b[5], b[6], b[7], b.size() == 9 ? b[8] : 0.0};
      } else if (a.name == "evaluation.best_parameters") {
        best.parameters = a.values;
      }
    }
    if (best.have && static_cast<int64_t>(best.parameters.size()) != method->parameter_count()) best = {};
    version = d->version;
    env_steps = d->env_steps;
    updates = d->updates;
    episodes = d->episodes;
    dropped_rollouts = d->dropped_rollouts;
    elapsed_before_s = d->elapsed_s;
    env::Rng::State st;
    for (int i = 0; i < 4; ++i) st.s[i] = d->rng_state[i];
    rng.set_state(st);
    spdlog::info("resumed from {}: version {}, {} env steps", path, version, env_steps);
  }

  void progress_line() {
    const double rate = step_rate.rate(10);
    const double total = static_cast<double>(config.runtime().total_env_steps());
    const double remaining = total - static_cast<double>(env_steps);
    double lag = 0;
    for (uint64_t l : recent_lags) lag += static_cast<double>(l);
    if (!recent_lags.empty()) lag /= recent_lags.size();
    std::printf("[%s] v%llu | %s/%s steps (%.1f%%) | %s steps/s | %.1f upd/s | lag %.2f | %s %.3f | return %.3f | "
                "%zu actors | ETA %s\n",
                config.name().c_str(), static_cast<unsigned long long>(version), human(env_steps).c_str(),
                human(total).c_str(), 100.0 * env_steps / total, human(rate).c_str(), update_rate.rate(10), lag,
                method->headline_metric().c_str(), headline_value(), mean_return(), actors.size(),
                duration(rate > 0 ? remaining / rate : NAN).c_str());
    std::fflush(stdout);
    last_progress_s = now_s();
  }

  void shutdown_actors(const std::string& reason) {
    proto::Envelope e;
    e.mutable_shutdown()->set_reason(reason);
    for (const auto& [id, a] : actors.all()) send(a.peer, e);
    // Give the notices time to leave (socket linger alone proved unreliable at
    // process exit), answering nothing but still reading what arrives.
    net::Received msg;
    const double until = now_s() + 0.5;
    while (now_s() < until) server->receive(20, msg);
  }
};

Learner::Learner(LearnerOptions options) : s_(std::make_unique<State>()) {
  s_->opt = std::move(options);
  config::validate(s_->config);
}

Learner::~Learner() = default;

std::string Learner::start() {
  State& s = *s_;
  fs::create_directories(s.opt.run_dir);
  s.lock = std::make_unique<RunDirLock>(s.opt.run_dir);
  s.run_id = read_or_create_run_id(s.opt.run_dir);
  s.incarnation = random_u64();
  s.rng.seed_with(env::mix_seed(s.config.seed(), 7));
  s.method = methods::make_learner_method(s.config);
  auto specs = rollout::common_fields(config::env_spec(s.config).view_size);
  for (auto& f : s.method->extra_fields()) specs.push_back(f);
  s.batcher = std::make_unique<Batcher>(specs, s.config.a2c().rollout_steps(), config::env_spec(s.config).view_size);
  s.require_rollouts_fit(specs);
  s.resume();
  // Only after the resume check: a refused start must leave the run's config as it was.
  config::save_run_config(s.config, s.opt.run_dir + "/config.pbtxt");
  s.start_shared_parameters();
  s.metrics = std::make_unique<MetricsLog>(s.opt.run_dir, s.version);
  if (const size_t cut = s.metrics->dropped_rows(); cut > 0) {
    spdlog::warn("metrics.csv: cut {} rows after v{}, the work since that checkpoint that this resume redoes", cut,
                 s.version);
  }
  if (const uint64_t interval = s.config.evaluation().interval_env_steps(); interval > 0) {
    s.validator = std::make_unique<Evaluator>(s.config, env::LayoutSplit::Validation);
    s.tester = std::make_unique<Evaluator>(s.config, env::LayoutSplit::Test);
    s.next_validation_steps = (s.env_steps / interval + 1) * interval;
  }
  if (auto frozen = load_frozen_model(s.config)) {
    s.frozen_model.emplace();
    wire::encode_frozen_model(*frozen, &*s.frozen_model);
    spdlog::info("serving a frozen {} model ({} parameters) from {} for the exploration bonus",
                 proto::BonusConfig::Kind_Name(s.config.method().goal().bonus().kind()), frozen->parameters.size(),
                 frozen->source.name());
  }

  const uint64_t limit = s.config.runtime().max_message_bytes();
  s.server = std::make_unique<net::ControlServer>(limit * 4);
  const std::string& url = s.config.runtime().learner_url();
  if (s.opt.curve) {
    s.server->require_curve(*s.opt.curve);
  } else if (net::parse_scheme(url) == net::Scheme::Tcp && !net::is_loopback(url)) {
    spdlog::warn("{} is reachable from other hosts and not authenticated: anyone who can reach it may join; "
                 "use --curve-key and --curve-allow (see irvic-keygen)", url);
  }
  s.control_endpoint = s.server->bind(url);
  std::ofstream(s.opt.run_dir + "/endpoint") << s.control_endpoint << "\n";
  spdlog::info("learner of run {} ({}) listening on {}", s.config.name(), s.run_id, s.control_endpoint);
  return s.control_endpoint;
}

int Learner::run() {
  State& s = *s_;
  if (!s.server) start();
  s.started_s = now_s();
  s.last_checkpoint_s = s.last_progress_s = s.last_expire_s = s.last_busy_end_s = s.started_s;
  s.step_rate.sample(s.started_s, s.env_steps);
  s.update_rate.sample(s.started_s, s.updates);
  const auto& rt = s.config.runtime();
  net::Received msg;
  std::string reason = "stopped";
  while (true) {
    if (s.opt.stop && s.opt.stop->load()) {
      reason = "the learner was stopped";
      break;
    }
    if (s.env_steps >= rt.total_env_steps()) {
      reason = "the step budget is reached";
      s.final_test();
      break;
    }
    const bool ready = s.queued_envs >= s.batch_envs();
    if (s.server->receive(ready ? 0 : 20, msg)) {
      s.handle(msg);
      for (int i = 0; i < 512 && s.server->receive(0, msg); ++i) s.handle(msg);
    }
    if (s.try_update()) {
      s.maybe_validate();
      s.last_busy_end_s = now_s();
    }
    s.grant_credits();

    const double now = now_s();
    if (now - s.last_expire_s > 0.5) {
      for (int id : s.actors.expire(now, rt.actor_timeout_s())) {
        spdlog::warn("actor {} timed out after {:.0f} s of silence; its credits go to others", id,
                     rt.actor_timeout_s());
      }
      if (now - s.last_busy_end_s > kMinCreditDeadline_s) {
        for (const auto& [id, held_s] : s.actors.reclaim_overdue(now, kMinCreditDeadline_s, kFirstCreditDeadline_s)) {
          spdlog::warn("actor {} held a credit for {:.1f} s without its rollout; the credit goes to others", id,
                       held_s);
        }
      }
      s.bytes_in_rate.sample(now, s.server->traffic().bytes_in);
      s.bytes_out_rate.sample(now, s.server->traffic().bytes_out);
      s.last_expire_s = now;
    }
    if (now - s.last_checkpoint_s > rt.checkpoint_interval_s()) s.periodic_checkpoint();
    if (s.opt.progress && now - s.last_progress_s > rt.progress_interval_s()) s.progress_line();
  }
  if (s.opt.progress) s.progress_line();
  s.checkpoint();
  s.shutdown_actors(reason);
  spdlog::info("run {} ends: {} ({} env steps, version {})", s.config.name(), reason, s.env_steps, s.version);
  return 0;
}

}  // namespace irvic::learner
