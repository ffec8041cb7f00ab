// irvic-bench-runtime [--json]: the runtime's parts in isolation, one core.
//   learner: A2C updates of the goal policy on synthetic batches, alone and
//            with the per-update intake work (rollout decode + validation,
//            batch assembly with observation encoding, parameter encoding);
//   actor:   sampling (envs + batched inference + rollout recording, and the
//            exploration bonus: a transfer config's frozen model is loaded as
//            the learner serves it) and the rollout encoding, without the
//            network, and with each rollout sent over tcp loopback to a
//            receiving thread as an actor streams to its learner; the split
//            per env step (env step, policy forward, bonus, recording,
//            encoding, messaging) and the bonus cache's hit rate.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "common/config/run_config.h"
#include "common/methods/learner_registry.h"
#include "common/methods/method.h"
#include "common/models/threads.h"
#include "common/net/sockets.h"
#include "common/sampling/sampler.h"
#include "common/system/allocator.h"
#include "common/wire/envelope.h"
#include "common/wire/parameters_codec.h"
#include "common/wire/rollout_codec.h"
#include "learner/batcher.h"
#include "learner/frozen_models.h"

using namespace irvic;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct SendingRate {
  double steps_per_s = 0;
  double send_s = 0;  // in the sends themselves (the actor's thread; ZeroMQ's I/O thread not counted)
  double steps = 0;
};

// Rollouts sampled, encoded and sent over tcp loopback to a thread that
// receives them, for `seconds`.
SendingRate rate_with_sending(sampling::Sampler& a, double seconds) {
  net::ControlServer server(uint64_t{1} << 30);
  const std::string url = server.bind("tcp://127.0.0.1:*");
  std::atomic<bool> done{false};
  std::thread receiver([&] {
    net::Received r;
    while (!done.load()) server.receive(50, r);
  });
  net::ControlClient client;
  client.connect(url);
  int rollouts = 0;
  SendingRate r;
  const auto t0 = Clock::now();
  while (since(t0) < seconds) {
    a.collect(0);
    proto::Envelope e = wire::make_envelope("bench");
    wire::encode_rollout(a.rollout(), e.mutable_rollout());
    const std::string bytes = wire::encode_envelope(e);
    const auto sent = Clock::now();
    client.send(bytes);
    r.send_s += since(sent);
    ++rollouts;
  }
  r.steps = static_cast<double>(rollouts) * a.rollout().num_steps() * a.rollout().num_envs();
  r.steps_per_s = r.steps / since(t0);
  done = true;
  receiver.join();
  return r;
}

sampling::Sampler make_sampler(const proto::RunConfig& cfg, int envs, uint64_t seed,
                               const bonus::FrozenModel* frozen) {
  sampling::SamplerOptions so;
  so.num_envs = envs;
  so.layouts = config::layout_choice(cfg);
  so.env_seed = seed;
  so.policy_seed = seed;
  so.rollout_steps = cfg.a2c().rollout_steps();
  so.frozen_model = frozen;
  return sampling::Sampler(cfg, so);
}

// The learner's rates on one batch: updates alone, and with the intake work
// of each update (decoding and validating the rollouts, assembling the batch,
// encoding the parameters to broadcast).
struct LearnerRates {
  double update_only = 0;  // env steps/s
  double with_intake = 0;
};

LearnerRates measure_learner(methods::LearnerMethod& method, const std::vector<std::string>& wire_rollouts,
                             const std::vector<rollout::FieldSpec>& fields, learner::Batcher& batcher, int T, int M,
                             double seconds) {
  auto intake = [&](std::vector<learner::QueuedRollout>& queued) {
    queued.clear();
    for (const auto& bytes : wire_rollouts) {
      learner::QueuedRollout q;
      q.message = std::make_unique<proto::Envelope>();
      wire::decode_envelope(bytes.data(), bytes.size(), "bench", q.message.get());
      q.view = wire::validate_rollout(q.message->rollout(), fields, T, M);
      q.num_envs = M;
      queued.push_back(std::move(q));
    }
    std::vector<const learner::QueuedRollout*> parts;
    for (const auto& q : queued) parts.push_back(&q);
    return &batcher.assemble(parts);
  };

  std::vector<learner::QueuedRollout> queued;
  const methods::Batch* batch = intake(queued);
  for (int i = 0; i < 10; ++i) method.update(*batch);
  const int steps_per_update = T * M * static_cast<int>(wire_rollouts.size());

  LearnerRates rates;
  int updates = 0;
  auto t0 = Clock::now();
  while (since(t0) < seconds) {
    method.update(*batch);
    ++updates;
  }
  rates.update_only = updates * steps_per_update / since(t0);

  updates = 0;
  t0 = Clock::now();
  while (since(t0) < seconds) {
    batch = intake(queued);
    method.update(*batch);
    proto::Envelope p = wire::make_envelope("bench");
    wire::encode_parameters(p.mutable_parameters(), updates, method.model_signature(), method.parameters(),
                            method.parameter_count(), {});
    const std::string bytes = wire::encode_envelope(p);
    ++updates;
  }
  rates.with_intake = updates * steps_per_update / since(t0);
  return rates;
}

// The actor's rates: sampling, with encoding, with sending; the split per env
// step (microseconds) from the sampler's own clocks and the bonus's.
struct ActorRates {
  double sampling = 0, with_encoding = 0, with_sending = 0;  // env steps/s
  double env_us = 0, policy_us = 0, bonus_us = 0, record_us = 0, encoding_us = 0, messaging_us = 0;
  double bonus_cache_hit_rate = NAN;
};

ActorRates measure_actor(sampling::Sampler& a, int T, int M, double seconds) {
  ActorRates r;
  const sampling::SamplingTimes times_before = a.times();
  const methods::BonusCosts bonus_before = a.policy().bonus_costs();
  int rollouts = 0;
  auto t0 = Clock::now();
  while (since(t0) < seconds) {
    a.collect(0);
    ++rollouts;
  }
  const double sampled_steps = static_cast<double>(rollouts) * T * M;
  r.sampling = sampled_steps / since(t0);
  const methods::BonusCosts bonus_after = a.policy().bonus_costs();
  const double bonus_s = bonus_after.seconds - bonus_before.seconds;
  r.env_us = (a.times().env_s - times_before.env_s) / sampled_steps * 1e6;
  r.bonus_us = bonus_s / sampled_steps * 1e6;
  r.policy_us = (a.times().policy_s - times_before.policy_s - bonus_s) / sampled_steps * 1e6;
  r.record_us = (a.times().record_s - times_before.record_s) / sampled_steps * 1e6;
  const int64_t lookups = bonus_after.cache.lookups - bonus_before.cache.lookups;
  if (lookups > 0) r.bonus_cache_hit_rate = static_cast<double>(bonus_after.cache.hits - bonus_before.cache.hits) / lookups;

  rollouts = 0;
  double encode_s = 0;
  t0 = Clock::now();
  while (since(t0) < seconds) {
    a.collect(0);
    const auto encoding = Clock::now();
    proto::Envelope e = wire::make_envelope("bench");
    wire::encode_rollout(a.rollout(), e.mutable_rollout());
    const std::string bytes = wire::encode_envelope(e);
    encode_s += since(encoding);
    ++rollouts;
  }
  r.with_encoding = static_cast<double>(rollouts) * T * M / since(t0);
  r.encoding_us = encode_s / (static_cast<double>(rollouts) * T * M) * 1e6;
  const SendingRate sending = rate_with_sending(a, seconds);
  r.with_sending = sending.steps_per_s;
  r.messaging_us = sending.send_s / sending.steps * 1e6;
  return r;
}

void report(const proto::RunConfig& cfg, int B, int T, int M, int64_t parameters, const LearnerRates& l,
            const ActorRates& a, bool json) {
  if (json) {
    const auto us = [](double v) { return std::round(v * 1000) / 1000; };
    const nlohmann::ordered_json out{
        {"env", cfg.env().name()},
        {"batch_envs", B},
        {"rollout_steps", T},
        {"envs_per_actor", M},
        {"parameters", parameters},
        {"learner_update_steps_per_s", std::llround(l.update_only)},
        {"learner_with_intake_steps_per_s", std::llround(l.with_intake)},
        {"actor_sampling_steps_per_s", std::llround(a.sampling)},
        {"actor_with_encoding_steps_per_s", std::llround(a.with_encoding)},
        {"actor_with_sending_steps_per_s", std::llround(a.with_sending)},
        {"actor_us_per_step",
         {{"env_step", us(a.env_us)},
          {"policy_forward", us(a.policy_us)},
          {"bonus", us(a.bonus_us)},
          {"recording", us(a.record_us)},
          {"encoding", us(a.encoding_us)},
          {"messaging", us(a.messaging_us)}}},
        {"bonus_cache_hit_rate", std::isnan(a.bonus_cache_hit_rate) ? nlohmann::ordered_json(nullptr)
                                                                     : nlohmann::ordered_json(a.bonus_cache_hit_rate)}};
    std::printf("%s\n", out.dump().c_str());
    return;
  }
  std::printf("%s, batch %d envs x %d steps, actors of %d envs, %lld parameters\n", cfg.env().name().c_str(), B, T, M,
              static_cast<long long>(parameters));
  std::printf("learner, update only            %10.0f env steps/s\n", l.update_only);
  std::printf("learner, update + intake        %10.0f env steps/s\n", l.with_intake);
  std::printf("actor, sampling                 %10.0f env steps/s\n", a.sampling);
  std::printf("actor, sampling + encoding      %10.0f env steps/s\n", a.with_encoding);
  std::printf("actor, + sending (tcp loopback) %10.0f env steps/s\n", a.with_sending);
  std::printf("actor, per env step: env %.2f us, policy forward %.2f us, bonus %.2f us, recording %.2f us, "
              "encoding %.2f us, messaging %.2f us\n",
              a.env_us, a.policy_us, a.bonus_us, a.record_us, a.encoding_us, a.messaging_us);
  if (!std::isnan(a.bonus_cache_hit_rate)) std::printf("bonus cache hit rate            %10.4f\n", a.bonus_cache_hit_rate);
}

}  // namespace

int run(int argc, char** argv);

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-bench-runtime: %s\n", e.what());
    return 1;
  }
}

int run(int argc, char** argv) {
  CLI::App app{"Learner and actor throughput of the irvic runtime, one core each"};
  std::string config_path;
  std::vector<std::string> overrides;
  bool json = false;
  double seconds = 5.0;
  app.add_option("--config", config_path, "run config (default: configs/goal_multiroom_n2s4.pbtxt)");
  app.add_option("--set", overrides, "config override (repeatable)");
  app.add_option("--seconds", seconds, "time per measurement")->check(CLI::PositiveNumber);
  app.add_flag("--json", json, "print one JSON object");
  CLI11_PARSE(app, argc, argv);
  system::keep_freed_memory_mapped();
  models::use_single_thread();

  auto cfg = config_path.empty() ? config::parse_run_config("", "defaults") : config::load_run_config(config_path);
  config::apply_overrides(cfg, overrides);
  config::validate(cfg);
  const int T = cfg.a2c().rollout_steps();
  const int B = cfg.a2c().batch_envs();
  const int M = cfg.runtime().envs_per_actor();
  const int rollouts_per_batch = (B + M - 1) / M;

  // Real rollouts from an actor form the synthetic batches.
  const auto frozen = learner::load_frozen_model(cfg);
  sampling::Sampler a = make_sampler(cfg, M, 1, frozen ? &*frozen : nullptr);
  auto learner_method = methods::make_learner_method(cfg);
  a.policy().set_parameters(
      {0, learner_method->parameters(), learner_method->parameter_count(), learner_method->actor_state()});
  std::vector<std::string> wire_rollouts;
  for (int i = 0; i < rollouts_per_batch; ++i) {
    a.collect(0);
    proto::Envelope e = wire::make_envelope("bench");
    wire::encode_rollout(a.rollout(), e.mutable_rollout());
    wire_rollouts.push_back(wire::encode_envelope(e));
  }
  learner::Batcher batcher(a.fields(), T, config::env_spec(cfg).view_size);
  const LearnerRates learner_rates = measure_learner(*learner_method, wire_rollouts, a.fields(), batcher, T, M, seconds);
  const ActorRates actor_rates = measure_actor(a, T, M, seconds);
  report(cfg, B, T, M, learner_method->parameter_count(), learner_rates, actor_rates, json);
  return 0;
}
