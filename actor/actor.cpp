#include "actor/actor.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <thread>

#include "actor/parameter_inbox.h"
#include "common/config/run_config.h"
#include "common/env/seed_streams.h"
#include "common/methods/method.h"
#include "common/net/sockets.h"
#include "common/sampling/sampler.h"
#include "common/system/clock.h"
#include "common/wire/envelope.h"
#include "common/wire/frozen_model_codec.h"
#include "common/wire/rollout_codec.h"

namespace irvic::actor {
namespace {

std::string hostname() {
  char buf[256] = {0};
  gethostname(buf, sizeof(buf) - 1);
  return buf;
}

uint64_t fresh_incarnation() {
  std::random_device rd;
  return (static_cast<uint64_t>(rd()) << 32) ^ rd() ^ static_cast<uint64_t>(getpid());
}

}  // namespace

struct Actor::State {
  ActorOptions opt;
  uint64_t incarnation = fresh_incarnation();
  net::ControlClient client;
  std::string run_id;
  int actor_id = -1;
  proto::RunConfig config;
  std::unique_ptr<sampling::Sampler> sampler;
  bool welcomed = false;
  bool welcomed_before = false;
  ParameterInbox parameters;
  uint32_t credits = 0;
  uint64_t min_version = 0;
  uint64_t sequence = 0;
  uint64_t env_steps = 0;
  double last_heard_s = 0.0;
  double last_heartbeat_s = 0.0;
  double last_hello_s = 0.0;
  uint64_t learner_incarnation = 0;
  proto::Envelope inbox;
  proto::Envelope outbox;
  std::string refusal;  // set when the run cannot use this actor as configured

  bool stopping() const { return opt.stop && opt.stop->load(); }
  std::string tag() const { return "actor " + std::to_string(actor_id); }
  bool ready_to_sample() const {
    return welcomed && credits > 0 && parameters.latest_version() >= min_version;
  }
  std::string encode(proto::Envelope& e) const;
  void send(proto::Envelope& e);
  void send_hello();
  void connect();
  void hello_again();
  void fall_back_to_socket(uint64_t version);
  void on_welcome(const proto::Welcome& w);
  // Returns false when the actor must stop (shutdown or fatal reject).
  bool handle(const net::Received& msg, int& exit_code);
  bool load_pending();
  void run_rollout();
  void heartbeat();
};

std::string Actor::State::encode(proto::Envelope& e) const {
  e.set_protocol_version(wire::kProtocolVersion);
  e.set_run_id(run_id);
  return wire::encode_envelope(e);
}

void Actor::State::send(proto::Envelope& e) { client.send(encode(e)); }

void Actor::State::send_hello() {
  proto::Envelope e = wire::make_envelope(run_id);
  auto* h = e.mutable_hello();
  h->set_actor_id(actor_id >= 0 ? actor_id : opt.actor_id);
  h->set_actor_incarnation(incarnation);
  h->set_num_envs(opt.num_envs);
  h->set_hostname(hostname());
  h->set_pid(getpid());
  client.send(wire::encode_envelope(e));
}

void Actor::State::connect() {
  client.close();
  client.connect(opt.learner_url, opt.curve ? &*opt.curve : nullptr);
  welcomed = false;
  credits = 0;
  parameters.clear_pending();
}

// Until the learner answers with a welcome, this actor does no work.
void Actor::State::hello_again() {
  welcomed = false;
  credits = 0;
  parameters.clear_pending();
  send_hello();
  last_hello_s = system::monotonic_s();
}

// A notice this actor cannot follow: take parameters over the socket from
// now on, and get the current ones with a fresh welcome.
void Actor::State::fall_back_to_socket(uint64_t version) {
  spdlog::warn("{}: could not read parameters v{} from shared memory; taking them over the socket", tag(), version);
  parameters.stop_shared();
  hello_again();
}

void Actor::State::on_welcome(const proto::Welcome& w) {
  const bool same_run = welcomed_before && run_id == inbox.run_id();
  run_id = inbox.run_id();
  actor_id = w.actor_id();
  if (!same_run) {
    config = w.config();
    config::validate(config);
    sampling::SamplerOptions so;
    so.num_envs = opt.num_envs > 0 ? opt.num_envs : config.runtime().envs_per_actor();
    so.layouts = config::layout_choice(config);
    const uint64_t seed =
        env::seed_streams::learner_rank_actors(config.seed(), config.runtime().data_parallel().rank());
    so.env_seed = env::seed_streams::actor_envs(seed, actor_id);
    so.policy_seed = env::seed_streams::actor_policy(seed, actor_id);
    so.rollout_steps = config.a2c().rollout_steps();
    // Decoded once: the frozen model never changes during a run.
    std::unique_ptr<bonus::FrozenModel> frozen;
    if (w.has_frozen_model()) frozen = std::make_unique<bonus::FrozenModel>(wire::decode_frozen_model(w.frozen_model()));
    so.frozen_model = frozen.get();
    sampler = std::make_unique<sampling::Sampler>(config, so);
  }
  welcomed_before = true;
  // The learner's state is authoritative: after a restart it may be at an
  // older version than the credits we last saw.
  learner_incarnation = w.learner_incarnation();
  min_version = 0;
  parameters.clear_pending();
  if (!parameters.load(w.parameters(), sampler->policy())) {
    throw wire::WireError("bad_parameters", "a welcome must carry its parameters");
  }
  welcomed = true;
  credits = 0;
  spdlog::info("{}: joined run {} ({} envs of {}), parameters v{}", tag(), run_id, sampler->envs().num_envs(),
               sampler->envs().spec().name(), parameters.loaded_version());
  parameters.open_shared(w, opt.shared_memory, tag());
  // Tells the learner at once whether this actor reads the segment.
  heartbeat();
}

bool Actor::State::handle(const net::Received& msg, int& exit_code) {
  const auto status = wire::decode_envelope(msg.data, msg.size, welcomed ? run_id : "", &inbox);
  if (status != wire::DecodeStatus::Ok) {
    spdlog::warn("{}: dropped a message from the learner ({})", tag(), wire::decode_status_name(status));
    return true;
  }
  // Only the learner of this run counts as heard: messages it drops (another
  // run's learner on the endpoint) must not keep it from reconnecting.
  last_heard_s = system::monotonic_s();
  switch (inbox.payload_case()) {
    case proto::Envelope::kWelcome:
      on_welcome(inbox.welcome());
      break;
    case proto::Envelope::kParameters:
      if (welcomed && inbox.parameters().learner_incarnation() == learner_incarnation) {
        parameters.offer(*inbox.mutable_parameters());
      }
      break;
    case proto::Envelope::kCredit:
      if (welcomed) {
        credits += inbox.credit().count();
        min_version = std::max<uint64_t>(min_version, inbox.credit().min_version());
      }
      break;
    case proto::Envelope::kShutdown:
      spdlog::info("{}: the learner ended the run ({})", tag(), inbox.shutdown().reason());
      exit_code = 0;
      return false;
    case proto::Envelope::kReject: {
      const std::string& reason = inbox.reject().reason();
      if (reason.rfind("fatal:", 0) == 0) {
        spdlog::error("{}: the learner refused this actor: {}", tag(), reason);
        exit_code = kExitRefused;
        return false;
      }
      // Until the hello is answered, further rejects are echoes of it.
      if (welcomed) {
        spdlog::info("{}: the learner does not know this actor ({}); saying hello again", tag(), reason);
        hello_again();
      }
      break;
    }
    default:
      break;
  }
  return true;
}

// Loads the pending parameters; false (and back to the socket) when their
// shared-memory slot could not be read.
bool Actor::State::load_pending() {
  uint64_t failed_version = 0;
  if (parameters.load_pending(sampler->policy(), &failed_version)) return true;
  fall_back_to_socket(failed_version);
  return false;
}

void Actor::State::run_rollout() {
  const rollout::Rollout& rollout = sampler->collect(parameters.loaded_version());
  env_steps += static_cast<uint64_t>(rollout.num_steps()) * rollout.num_envs();
  outbox.Clear();
  auto* r = outbox.mutable_rollout();
  wire::encode_rollout(rollout, r);
  r->set_actor_id(actor_id);
  r->set_actor_incarnation(incarnation);
  r->set_sequence(sequence++);
  const std::string bytes = encode(outbox);
  if (bytes.size() > config.runtime().max_message_bytes()) {
    refusal = "a rollout of " + std::to_string(bytes.size()) + " bytes (" + std::to_string(sampler->envs().num_envs()) +
              " envs) exceeds the run's runtime.max_message_bytes = " +
              std::to_string(config.runtime().max_message_bytes()) +
              ": the learner would drop every one; raise the limit or run fewer envs per actor";
    return;
  }
  client.send(bytes);
  --credits;
}

void Actor::State::heartbeat() {
  proto::Envelope e;
  auto* h = e.mutable_heartbeat();
  h->set_actor_id(actor_id);
  h->set_actor_incarnation(incarnation);
  h->set_env_steps(env_steps);
  h->set_param_version(parameters.latest_version());
  if (const auto token = parameters.shared_token()) h->set_shared_parameters_token(*token);
  send(e);
  last_heartbeat_s = system::monotonic_s();
}

Actor::Actor(ActorOptions options) : s_(std::make_unique<State>()) {
  s_->opt = std::move(options);
  s_->run_id = s_->opt.run_id;
  s_->actor_id = s_->opt.actor_id;
}

Actor::~Actor() = default;

int Actor::run() {
  State& s = *s_;
  net::parse_scheme(s.opt.learner_url);
  s.connect();
  const double started = system::monotonic_s();
  s.last_heard_s = system::monotonic_s();
  int exit_code = 0;
  net::Received msg;
  for (;;) {
    if (s.stopping()) return 0;
    const double now = system::monotonic_s();
    const double heartbeat_s = s.welcomed ? s.config.runtime().heartbeat_interval_s() : 1.0;
    const double timeout_s = s.welcomed ? s.config.runtime().actor_timeout_s() : 5.0;

    if (!s.welcomed) {
      if (const std::string failure = s.client.handshake_failure(); !failure.empty()) {
        spdlog::error("{}: cannot join {}: {}", s.tag(), s.opt.learner_url, failure);
        return 1;
      }
      if (now - s.last_hello_s > 1.0) {
        s.send_hello();
        s.last_hello_s = now;
      }
      if (s.opt.give_up_after_s > 0 && now - s.last_heard_s > s.opt.give_up_after_s &&
          now - started > s.opt.give_up_after_s) {
        spdlog::error("{}: no learner answered at {} for {:.0f} s", s.tag(), s.opt.learner_url, s.opt.give_up_after_s);
        return 1;
      }
    } else {
      if (now - s.last_heartbeat_s > heartbeat_s) s.heartbeat();
      if (now - s.last_heard_s > timeout_s) {
        spdlog::warn("{}: the learner has been silent for {:.0f} s; reconnecting", s.tag(), now - s.last_heard_s);
        s.connect();
        s.last_heard_s = now;
        continue;
      }
    }

    if (!s.ready_to_sample()) s.client.wait(20);
    try {
      for (int i = 0; i < 64 && s.client.receive(0, msg); ++i) {
        if (!s.handle(msg, exit_code)) return exit_code;
      }
    } catch (const std::exception& e) {
      spdlog::error("{}: {}", s.tag(), e.what());
      return 1;
    }
    if (s.ready_to_sample() && s.load_pending()) s.run_rollout();
    if (!s.refusal.empty()) {
      spdlog::error("{}: {}", s.tag(), s.refusal);
      return kExitRefused;
    }
  }
}

}  // namespace irvic::actor
