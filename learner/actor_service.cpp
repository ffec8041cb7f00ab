#include "learner/actor_service.h"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "common/config/run_config.h"
#include "common/system/clock.h"
#include "common/wire/envelope.h"
#include "common/wire/parameters_codec.h"
#include "common/wire/rollout_codec.h"

namespace irvic::learner {
ActorService::ActorService(ActorServiceOptions options)
    : opt_(std::move(options)),
      config_(*opt_.config),
      limits_(pipeline_limits(config_)),
      server_(std::make_unique<net::ControlServer>(config_.runtime().max_message_bytes() * 4)),
      queue_(limits_) {
  if (opt_.curve) server_->require_curve(*opt_.curve);
}

ActorService::~ActorService() = default;

std::string ActorService::bind(const std::string& url) {
  if (!opt_.curve && net::parse_scheme(url) == net::Scheme::Tcp && !net::is_loopback(url)) {
    spdlog::warn("{} is reachable from other hosts and not authenticated: anyone who can reach it may join; "
                 "use --curve-key and --curve-allow (see irvic-keygen)", url);
  }
  return server_->bind(url);
}

void ActorService::start_shared_parameters() {
  if (!config_.runtime().shared_memory_parameters()) return;
  if (const int stale = net::remove_stale_shared_parameters(opt_.run_id); stale > 0) {
    spdlog::info("removed {} shared-memory segment(s) left by earlier learners of this run", stale);
  }
  try {
    shared_ = std::make_unique<net::SharedParameterWriter>(net::shared_parameters_name(opt_.run_id, opt_.incarnation),
                                                           system::os_random_u64(), opt_.method->parameter_count(),
                                                           limits_.shared_parameter_slots());
  } catch (const std::exception& e) {
    spdlog::warn("{}; actors on this host get parameters over the socket", e.what());
  }
}

void ActorService::require_rollouts_fit(const proto::RunConfig& config, const std::string& run_id,
                                        const std::vector<rollout::FieldSpec>& fields) {
  const rollout::Rollout r(fields, config.a2c().rollout_steps(), config.runtime().envs_per_actor());
  proto::Envelope e = wire::make_envelope(run_id);
  wire::encode_rollout(r, e.mutable_rollout());
  const size_t bytes = wire::encode_envelope(e).size() + 64;  // ids and sequence numbers
  if (bytes > config.runtime().max_message_bytes()) {
    throw std::runtime_error("runtime.max_message_bytes = " + std::to_string(config.runtime().max_message_bytes()) +
                             " is under one rollout of runtime.envs_per_actor = " +
                             std::to_string(config.runtime().envs_per_actor()) + " envs (" + std::to_string(bytes) +
                             " bytes): every rollout would be dropped; raise it to at least " + std::to_string(bytes));
  }
}

void ActorService::count_dropped(const std::string& reason, uint64_t rollouts) {
  dropped_[reason] += rollouts;
  dropped_rollouts_ += rollouts;
}

void ActorService::restore_counters(uint64_t episodes, uint64_t dropped_rollouts) {
  episodes_ = episodes;
  dropped_rollouts_ = dropped_rollouts;
}

void ActorService::reject(const std::string& peer, const std::string& counter, const std::string& reason) {
  ++rejected_[counter];
  if (peer.empty()) return;
  proto::Envelope e = wire::make_envelope(opt_.run_id);
  e.mutable_reject()->set_reason(reason);
  server_->send(peer, wire::encode_envelope(e));
}

void ActorService::send(const std::string& peer, proto::Envelope& e) {
  e.set_protocol_version(wire::kProtocolVersion);
  e.set_run_id(opt_.run_id);
  server_->send(peer, wire::encode_envelope(e));
}

void ActorService::fill_parameters(proto::Parameters* p, bool values_in_shared_memory) {
  const methods::LearnerMethod& method = *opt_.method;
  std::vector<wire::NamedFloats> state;
  const auto arrays = method.actor_state();
  for (const auto& a : arrays) state.push_back({a.name, a.shape, a.values.data(), a.values.size()});
  if (values_in_shared_memory) {
    wire::encode_parameter_notice(p, version_, method.model_signature(), state);
  } else {
    wire::encode_parameters(p, version_, method.model_signature(), method.parameters(), method.parameter_count(),
                            state);
  }
  p->set_learner_incarnation(opt_.incarnation);
}

// The current version as a message: with the values, or for an actor that
// reads the shared segment, a notice (the values written there once).
const std::string& ActorService::parameters_message(bool values_in_shared_memory) {
  VersionedMessage& m = values_in_shared_memory ? notice_message_ : params_message_;
  if (m.version != version_ || m.bytes.empty()) {
    if (values_in_shared_memory) shared_->publish(version_, opt_.method->parameters());
    proto::Envelope e = wire::make_envelope(opt_.run_id);
    fill_parameters(e.mutable_parameters(), values_in_shared_memory);
    m.bytes = wire::encode_envelope(e);
    m.version = version_;
  }
  return m.bytes;
}

void ActorService::poll(int timeout_ms) {
  net::Received msg;
  if (!server_->receive(timeout_ms, msg)) return;
  handle(msg);
  for (int i = 0; i < 512 && server_->receive(0, msg); ++i) handle(msg);
}

void ActorService::handle(const net::Received& msg) {
  if (msg.size > config_.runtime().max_message_bytes()) {
    reject("", "oversized", "");
    return;
  }
  const auto status = wire::decode_envelope(msg.data, msg.size, "", &inbox_);
  if (status != wire::DecodeStatus::Ok) {
    reject("", wire::decode_status_name(status), "");
    return;
  }
  if (inbox_.payload_case() == proto::Envelope::kHello) {
    on_hello(msg, inbox_.hello());
    return;
  }
  if (inbox_.payload_case() == proto::Envelope::kStatsRequest) {
    on_stats_request(msg);
    return;
  }
  if (inbox_.run_id() != opt_.run_id) {
    reject(msg.peer, "wrong_run_id", "unknown actor: wrong run id");
    return;
  }
  switch (inbox_.payload_case()) {
    case proto::Envelope::kRollout:
      on_rollout(msg);
      break;
    case proto::Envelope::kHeartbeat:
      on_heartbeat(msg, inbox_.heartbeat());
      break;
    default:
      reject("", "unexpected_message", "");
  }
}

void ActorService::on_hello(const net::Received& msg, const proto::Hello& h) {
  if (!inbox_.run_id().empty() && inbox_.run_id() != opt_.run_id) {
    reject(msg.peer, "wrong_run_id", "fatal: this learner runs " + opt_.run_id + ", not " + inbox_.run_id());
    return;
  }
  const int envs = h.num_envs() > 0 ? h.num_envs() : config_.runtime().envs_per_actor();
  if (envs > config::kMaxEnvsPerActor) {
    reject(msg.peer, "bad_hello", "fatal: too many envs in one actor (" + std::to_string(envs) + " > " +
                                      std::to_string(config::kMaxEnvsPerActor) + ")");
    return;
  }
  // A hello repeated on the same socket (an actor re-sends each second until
  // welcomed; a restarted actor has a new socket) gets no second welcome,
  // whatever incarnation it names, within a second of the last one, or
  // while that one is unanswered until the peer would time out: each welcome
  // carries the parameters, and a flood of them would pile up in the
  // socket's queue to a peer that does not read.
  const ActorRecord* known = actors_.by_peer(msg.peer);
  const double rewelcome_after_s = known && known->pending() ? config_.runtime().actor_timeout_s() : 1.0;
  if (known && system::monotonic_s() - known->welcomed_s < rewelcome_after_s) {
    ++rejected_["repeated_hello"];
    return;
  }
  // Many sockets at once: no more welcomes in flight than max_pending_actors.
  if (!known && actors_.pending() >= static_cast<size_t>(config_.runtime().max_pending_actors())) {
    reject(msg.peer, "pending_limit",
           "busy: " + std::to_string(config_.runtime().max_pending_actors()) +
               " actors have not answered their welcome yet (runtime.max_pending_actors); say hello again");
    return;
  }
  if (!known && actors_.size() >= static_cast<size_t>(config_.runtime().max_actors())) {
    reject(msg.peer, "too_many_actors",
           "fatal: this learner has its maximum of " + std::to_string(config_.runtime().max_actors()) +
               " actors (runtime.max_actors)");
    return;
  }
  bool replaced = false;
  ActorRecord& a =
      actors_.admit(h.actor_id(), h.actor_incarnation(), msg.peer, envs, h.hostname(), h.pid(), system::monotonic_s(), &replaced);
  proto::Envelope e;
  auto* w = e.mutable_welcome();
  w->set_actor_id(a.id);
  w->set_actor_incarnation(a.incarnation);
  *w->mutable_config() = config_;
  fill_parameters(w->mutable_parameters());
  w->set_learner_incarnation(opt_.incarnation);
  if (opt_.frozen_model) *w->mutable_frozen_model() = *opt_.frozen_model;
  if (shared_) {
    auto* sp = w->mutable_shared_parameters();
    sp->set_name(shared_->name());
    sp->set_token(shared_->token());
    sp->set_floats(shared_->floats());
  }
  send(msg.peer, e);
  a.welcomed_s = system::monotonic_s();
  a.sent_version = version_;
  a.reads_shared_parameters = false;  // until its heartbeat says it opened the segment
  spdlog::info("actor {} joined from {} (pid {}, {} envs){}", a.id, a.hostname, a.pid, a.num_envs,
               replaced ? ", replacing its previous incarnation" : "");
}

void ActorService::on_rollout(const net::Received& msg) {
  const proto::Rollout& header = inbox_.rollout();
  ActorRecord* a = actors_.by_peer(msg.peer);
  if (!a || a->id != header.actor_id() || a->incarnation != header.actor_incarnation()) {
    reject(msg.peer, "unknown_actor", "unknown actor: say hello");
    return;
  }
  a->last_heard_s = system::monotonic_s();
  // A rollout sent again (a buggy or hostile client, a replay) is never
  // trained on twice, nor taken as the answer to a credit.
  if (header.sequence() < a->next_sequence) {
    reject("", "repeated_rollout", "");
    return;
  }
  actors_.answered(*a, a->last_heard_s);
  if (header.param_version() > version_) {
    reject("", "future_version", "");
    return;
  }
  // The queue owns the decoded message; the validated view points into it.
  QueuedRollout q;
  q.message = std::make_unique<proto::Envelope>();
  q.message->Swap(&inbox_);
  const proto::Rollout& r = q.message->rollout();
  try {
    q.view = wire::validate_rollout(r, opt_.rollout_fields, config_.a2c().rollout_steps(), a->num_envs);
  } catch (const wire::WireError& e) {
    ++rejected_[e.reason()];
    spdlog::warn("dropped a rollout from actor {}: {}", a->id, printable_peer_string(e.what(), 512));
    return;
  }
  a->next_sequence = r.sequence() + 1;
  q.actor_id = a->id;
  q.param_version = r.param_version();
  q.sequence = r.sequence();
  q.num_envs = r.num_envs();
  const int num_envs = r.num_envs(), new_episodes = r.episodes_size();
  if (!queue_.push(std::move(q))) {
    count_dropped("queue_full", 1);
    return;
  }
  ++a->rollouts;
  // Counted from what arrives, not from heartbeats: a rate from the first second on.
  a->env_steps += static_cast<uint64_t>(num_envs) * config_.a2c().rollout_steps();
  a->rate.sample(a->last_heard_s, a->env_steps);
  episodes_ += static_cast<uint64_t>(new_episodes);
}

void ActorService::on_heartbeat(const net::Received& msg, const proto::Heartbeat& h) {
  ActorRecord* a = actors_.by_peer(msg.peer);
  if (!a || a->id != h.actor_id() || a->incarnation != h.actor_incarnation()) {
    reject(msg.peer, "unknown_actor", "unknown actor: say hello");
    return;
  }
  a->last_heard_s = system::monotonic_s();
  a->reads_shared_parameters = shared_ && h.shared_parameters_token() == shared_->token();
  proto::Envelope e;
  *e.mutable_heartbeat() = h;
  send(msg.peer, e);
}

void ActorService::on_stats_request(const net::Received& msg) {
  proto::Envelope e;
  fill_stats(e.mutable_stats_reply());
  send(msg.peer, e);
}

void ActorService::fill_stats(proto::StatsReply* s) const {
  if (fill_learner_stats_) fill_learner_stats_(s);
  s->set_queue_depth(static_cast<uint32_t>(queue_.size()));
  s->set_queue_envs(static_cast<uint32_t>(queue_.queued_envs()));
  s->set_queue_capacity_envs(static_cast<uint32_t>(limits_.queue_capacity_envs()));
  for (const auto& [k, v] : dropped_) {
    auto* c = s->add_dropped();
    c->set_name(k);
    c->set_value(v);
  }
  auto rejected_now = rejected_;
  const net::RefusedConnections refused = server_->refused();
  if (refused.unauthorized_key) rejected_now["unauthorized_key"] = refused.unauthorized_key;
  if (refused.failed_handshake) rejected_now["failed_handshake"] = refused.failed_handshake;
  for (const auto& [k, v] : rejected_now) {
    auto* c = s->add_rejected();
    c->set_name(k);
    c->set_value(v);
  }
  s->set_bytes_in_per_s(bytes_in_rate_.rate(10));
  s->set_bytes_out_per_s(bytes_out_rate_.rate(10));
  const double now = system::monotonic_s();
  for (const auto& [id, a] : actors_.all()) {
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
}

void ActorService::grant_credits() {
  if (static_cast<int>(actors_.size()) < config_.runtime().min_actors()) return;
  const auto per_actor = static_cast<uint32_t>(config_.runtime().credits_per_actor());
  for (ActorRecord* a : actors_.grant_credits(queue_.queued_envs(), limits_.credit_target_envs(), per_actor, system::monotonic_s())) {
    // Each version reaches each actor once, just before the credit that uses it.
    if (a->sent_version < version_) {
      server_->send(a->peer, parameters_message(a->reads_shared_parameters));
      a->sent_version = version_;
    }
    proto::Envelope e;
    auto* c = e.mutable_credit();
    c->set_count(1);
    c->set_min_version(version_);
    c->set_learner_version(version_);
    send(a->peer, e);
  }
}

void ActorService::housekeeping(double now, double idle_s) {
  for (int id : actors_.expire(now, config_.runtime().actor_timeout_s())) {
    spdlog::warn("actor {} timed out after {:.0f} s of silence; its credits go to others", id,
                 config_.runtime().actor_timeout_s());
  }
  if (idle_s > kMinCreditDeadline_s) {
    for (const auto& [id, held_s] : actors_.reclaim_overdue(now, kMinCreditDeadline_s, kFirstCreditDeadline_s)) {
      spdlog::warn("actor {} held a credit for {:.1f} s without its rollout; the credit goes to others", id, held_s);
    }
  }
  bytes_in_rate_.sample(now, server_->traffic().bytes_in);
  bytes_out_rate_.sample(now, server_->traffic().bytes_out);
}

void ActorService::shutdown_actors(const std::string& reason) {
  proto::Envelope e;
  e.mutable_shutdown()->set_reason(reason);
  for (const auto& [id, a] : actors_.all()) send(a.peer, e);
  // Give the notices time to leave (socket linger alone proved unreliable at
  // process exit), answering nothing but still reading what arrives.
  net::Received msg;
  const double until = system::monotonic_s() + 0.5;
  while (system::monotonic_s() < until) server_->receive(20, msg);
}

std::vector<const QueuedRollout*> ActorService::next_batch(uint64_t version) {
  if (const int stale = queue_.drop_stale(version); stale > 0) count_dropped("stale", static_cast<uint64_t>(stale));
  return queue_.next_batch();
}

void ActorService::release_batch(size_t rollouts, bool trained) {
  if (!trained) count_dropped("non_finite_update", rollouts);
  queue_.pop_batch(rollouts);
}

}  // namespace irvic::learner
