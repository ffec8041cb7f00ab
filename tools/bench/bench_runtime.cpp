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

  auto intake = [&](std::vector<learner::QueuedRollout>& queued) {
    queued.clear();
    for (const auto& bytes : wire_rollouts) {
      learner::QueuedRollout q;
      q.message = std::make_unique<proto::Envelope>();
      wire::decode_envelope(bytes.data(), bytes.size(), "bench", q.message.get());
      q.view = wire::validate_rollout(q.message->rollout(), a.fields(), T, M);
      q.num_envs = M;
      queued.push_back(std::move(q));
    }
    std::vector<const learner::QueuedRollout*> parts;
    for (const auto& q : queued) parts.push_back(&q);
    return &batcher.assemble(parts);
  };

  std::vector<learner::QueuedRollout> queued;
  const methods::Batch* batch = intake(queued);
  for (int i = 0; i < 10; ++i) learner_method->update(*batch);
  const int steps_per_update = T * M * rollouts_per_batch;

  int updates = 0;
  auto t0 = Clock::now();
  while (since(t0) < seconds) {
    learner_method->update(*batch);
    ++updates;
  }
  const double update_only = updates * steps_per_update / since(t0);

  updates = 0;
  t0 = Clock::now();
  while (since(t0) < seconds) {
    batch = intake(queued);
    learner_method->update(*batch);
    proto::Envelope p = wire::make_envelope("bench");
    wire::encode_parameters(p.mutable_parameters(), updates, learner_method->model_signature(),
                            learner_method->parameters(), learner_method->parameter_count(), {});
    const std::string bytes = wire::encode_envelope(p);
    ++updates;
  }
  const double learner_full = updates * steps_per_update / since(t0);

  // The sampling loop's split: the sampler's own clocks and the bonus's.
  const sampling::SamplingTimes times_before = a.times();
  const methods::BonusCosts bonus_before = a.policy().bonus_costs();
  int rollouts = 0;
  t0 = Clock::now();
  while (since(t0) < seconds) {
    a.collect(0);
    ++rollouts;
  }
  const double sampling_s = since(t0);
  const double sampling = static_cast<double>(rollouts) * T * M / sampling_s;
  const double sampled_steps = static_cast<double>(rollouts) * T * M;
  const methods::BonusCosts bonus_after = a.policy().bonus_costs();
  const double bonus_s = bonus_after.seconds - bonus_before.seconds;
  // Per env step, in microseconds.
  const double env_us = (a.times().env_s - times_before.env_s) / sampled_steps * 1e6;
  const double bonus_us = bonus_s / sampled_steps * 1e6;
  const double policy_us = (a.times().policy_s - times_before.policy_s - bonus_s) / sampled_steps * 1e6;
  const double record_us = (a.times().record_s - times_before.record_s) / sampled_steps * 1e6;
  const int64_t lookups = bonus_after.cache.lookups - bonus_before.cache.lookups;
  const double hit_rate =
      lookups > 0 ? static_cast<double>(bonus_after.cache.hits - bonus_before.cache.hits) / lookups : NAN;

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
  const double actor_full = static_cast<double>(rollouts) * T * M / since(t0);
  const double encoding_us = encode_s / (static_cast<double>(rollouts) * T * M) * 1e6;
  const SendingRate sending = rate_with_sending(a, seconds);
  const double actor_sending = sending.steps_per_s;
  const double messaging_us = sending.send_s / sending.steps * 1e6;

  if (json) {
    const auto us = [](double v) { return std::round(v * 1000) / 1000; };
    const nlohmann::ordered_json out{
        {"env", cfg.env().name()},
        {"batch_envs", B},
        {"rollout_steps", T},
        {"envs_per_actor", M},
        {"parameters", learner_method->parameter_count()},
        {"learner_update_steps_per_s", std::llround(update_only)},
        {"learner_with_intake_steps_per_s", std::llround(learner_full)},
        {"actor_sampling_steps_per_s", std::llround(sampling)},
        {"actor_with_encoding_steps_per_s", std::llround(actor_full)},
        {"actor_with_sending_steps_per_s", std::llround(actor_sending)},
        {"actor_us_per_step",
         {{"env_step", us(env_us)},
          {"policy_forward", us(policy_us)},
          {"bonus", us(bonus_us)},
          {"recording", us(record_us)},
          {"encoding", us(encoding_us)},
          {"messaging", us(messaging_us)}}},
        {"bonus_cache_hit_rate", std::isnan(hit_rate) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(hit_rate)}};
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("%s, batch %d envs x %d steps, actors of %d envs, %lld parameters\n", cfg.env().name().c_str(), B, T,
                M, static_cast<long long>(learner_method->parameter_count()));
    std::printf("learner, update only            %10.0f env steps/s\n", update_only);
    std::printf("learner, update + intake        %10.0f env steps/s\n", learner_full);
    std::printf("actor, sampling                 %10.0f env steps/s\n", sampling);
    std::printf("actor, sampling + encoding      %10.0f env steps/s\n", actor_full);
    std::printf("actor, + sending (tcp loopback) %10.0f env steps/s\n", actor_sending);
    std::printf("actor, per env step: env %.2f us, policy forward %.2f us, bonus %.2f us, recording %.2f us, "
                "encoding %.2f us, messaging %.2f us\n",
                env_us, policy_us, bonus_us, record_us, encoding_us, messaging_us);
    if (!std::isnan(hit_rate)) std::printf("bonus cache hit rate            %10.4f\n", hit_rate);
  }
  return 0;
}
