#pragma once
// The learner's side of the actor protocol (docs/protocol.md):
// admits actors (hello / welcome), validates their rollouts into the rollout
// queue, grants rollout credits, sends each parameter version once to each
// actor (over the socket or as a notice for the shared-memory segment),
// answers heartbeats and irvic-stats, reclaims the credits of stuck actors and
// forgets silent ones. Invalid input is counted ("rejected") and dropped, never
// fatal. The only part of the learner that sends or receives.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/methods/method.h"
#include "common/net/curve_keys.h"
#include "common/net/shared_parameters.h"
#include "common/net/sockets.h"
#include "irvic/config.pb.h"
#include "irvic/wire.pb.h"
#include "learner/actor_registry.h"
#include "learner/pipeline_limits.h"
#include "learner/rate_window.h"
#include "learner/rollout_queue.h"

namespace irvic::learner {

// A credit is reclaimed after 10x its actor's usual rollout time, never
// sooner than this, and only once the learner itself has waited this long
// with nothing to do (its own evaluations and updates delay rollouts too).
constexpr double kMinCreditDeadline_s = 5.0;
// Before an actor's first rollout (its envs are still being built): the deadline.
constexpr double kFirstCreditDeadline_s = 10.0;

struct ActorServiceOptions {
  const proto::RunConfig* config = nullptr;  // sent in every welcome
  std::string run_id;
  uint64_t incarnation = 0;                   // this learner process
  const methods::LearnerMethod* method = nullptr;  // the parameters served
  std::vector<rollout::FieldSpec> rollout_fields;  // what a rollout must hold
  std::optional<proto::FrozenModel> frozen_model;  // served with every welcome
  std::optional<net::ServerCurve> curve;
};

class ActorService {
 public:
  explicit ActorService(ActorServiceOptions options);
  ~ActorService();

  // Binds the control endpoint; returns the endpoint actually bound.
  std::string bind(const std::string& url);
  // Same-host actors' parameters (runtime.shared_memory_parameters), after a resume set the version.
  void start_shared_parameters();
  // The parameter version actors are to sample with from now on.
  void set_version(uint64_t version) { version_ = version; }

  // Handles what arrives within timeout_ms (and up to 512 more at once).
  void poll(int timeout_ms);
  // Tops up the actors' credits to the pipeline's target.
  void grant_credits();
  // Expires silent actors and, when the learner has been idle for
  // idle_s, reclaims overdue credits; samples the traffic rates.
  void housekeeping(double now_s, double idle_s);
  // Tells every actor the run is over and lets the notices leave.
  void shutdown_actors(const std::string& reason);

  // The next batch's rollouts, oldest first (empty until a batch is
  // complete), after dropping those sampled more than max_policy_lag
  // versions before `version` (counted as "stale"). They stay queued until
  // release_batch.
  std::vector<const QueuedRollout*> next_batch(uint64_t version);
  // After the update: the batch's rollouts leave the queue; `trained` false
  // (a skipped update) counts them as dropped ("non_finite_update").
  void release_batch(size_t rollouts, bool trained);
  bool batch_ready() const { return queue_.ready(); }
  const ActorRegistry& actors() const { return actors_; }
  uint64_t dropped_rollouts() const { return dropped_rollouts_; }
  // Episodes that ended in the rollouts accepted (a run's total, with a resumed one's).
  uint64_t episodes() const { return episodes_; }
  void restore_counters(uint64_t episodes, uint64_t dropped_rollouts);
  // The learner's part of an irvic-stats reply (run, version, rates, lags, metric).
  void on_stats(std::function<void(proto::StatsReply*)> fill) { fill_learner_stats_ = std::move(fill); }
  // The whole reply, as irvic-stats gets it: the learner's part, then the
  // service's (queue, drops and rejections, bytes, actors).
  void fill_stats(proto::StatsReply* reply) const;

  // A runtime.max_message_bytes under one rollout of runtime.envs_per_actor envs
  // would drop every rollout and the run would wait for ever: refuse it at start.
  static void require_rollouts_fit(const proto::RunConfig& config, const std::string& run_id,
                                   const std::vector<rollout::FieldSpec>& fields);

 private:
  // Used-to-be-valid input discarded (stale, queue_full, non_finite_update), by reason.
  void count_dropped(const std::string& reason, uint64_t rollouts);
  void handle(const net::Received& msg);
  void on_hello(const net::Received& msg, const proto::Hello& h);
  void on_rollout(const net::Received& msg);
  void on_heartbeat(const net::Received& msg, const proto::Heartbeat& h);
  void on_stats_request(const net::Received& msg);
  void reject(const std::string& peer, const std::string& counter, const std::string& reason);
  void send(const std::string& peer, proto::Envelope& e);
  void fill_parameters(proto::Parameters* p, bool values_in_shared_memory = false);
  const std::string& parameters_message(bool values_in_shared_memory);

  ActorServiceOptions opt_;
  const proto::RunConfig& config_;
  PipelineLimits limits_;
  std::unique_ptr<net::ControlServer> server_;
  ActorRegistry actors_;
  RolloutQueue queue_;
  uint64_t version_ = 0;
  uint64_t episodes_ = 0;
  uint64_t dropped_rollouts_ = 0;
  std::map<std::string, uint64_t> dropped_;   // used-to-be-valid input discarded
  std::map<std::string, uint64_t> rejected_;  // invalid input
  RateWindow bytes_in_rate_, bytes_out_rate_;
  std::function<void(proto::StatsReply*)> fill_learner_stats_;
  proto::Envelope inbox_;
  // A parameter message serialized once per version.
  struct VersionedMessage {
    std::string bytes;
    uint64_t version = 0;
  };
  VersionedMessage params_message_;  // with the values
  VersionedMessage notice_message_;  // values in `shared_`
  std::unique_ptr<net::SharedParameterWriter> shared_;
};

}  // namespace irvic::learner
