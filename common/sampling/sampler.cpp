#include "common/sampling/sampler.h"

#include <chrono>

#include "common/config/run_config.h"

namespace irvic::sampling {
namespace {

std::vector<rollout::FieldSpec> rollout_fields(int view_size, const methods::ActorPolicy& policy) {
  auto specs = rollout::common_fields(view_size);
  for (auto& f : policy.extra_fields()) specs.push_back(f);
  return specs;
}

}  // namespace

env::VectorEnvOptions vector_env_options(const proto::RunConfig& config, int num_envs, const env::LayoutChoice& layouts,
                                         uint64_t seed) {
  env::VectorEnvOptions vo;
  vo.spec = config::env_spec(config);
  vo.num_envs = num_envs;
  vo.layouts = layouts;
  vo.seed = seed;
  return vo;
}

Sampler::Sampler(const proto::RunConfig& config, const SamplerOptions& options)
    : envs_(vector_env_options(config, options.num_envs, options.layouts, options.env_seed)),
      policy_(methods::make_actor_policy(config, options.num_envs, options.policy_seed, options.frozen_model)),
      fields_(rollout_fields(envs_.spec().view_size, *policy_)),
      rollout_(fields_, options.rollout_steps, options.num_envs),
      recorder_(envs_, rollout_),
      actions_(static_cast<size_t>(options.num_envs), 0) {
  envs_.reset_all();
}

const rollout::Rollout& Sampler::collect(uint64_t param_version) {
  rollout_.param_version = param_version;
  rollout_.episodes.clear();
  recorder_.record_observation(0);
  policy_->begin_rollout(envs_, rollout_);
  // Six clock reads per step of all M envs: noise next to the step itself.
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  for (int t = 0; t < rollout_.num_steps(); ++t) {
    const auto t0 = Clock::now();
    policy_->act(envs_.observations(), t, actions_.data(), rollout_);
    const auto t1 = Clock::now();
    envs_.step(actions_.data());
    const auto t2 = Clock::now();
    recorder_.record_step(t, actions_.data());
    const auto t3 = Clock::now();
    policy_->after_step(envs_, t, rollout_);
    const auto t4 = Clock::now();
    recorder_.record_observation(t + 1);
    const auto t5 = Clock::now();
    times_.policy_s += seconds(t0, t1) + seconds(t3, t4);
    times_.env_s += seconds(t1, t2);
    times_.record_s += seconds(t2, t3) + seconds(t4, t5);
  }
  return rollout_;
}

void Sampler::begin() { policy_->begin_rollout(envs_, rollout_); }

void Sampler::step() {
  policy_->act(envs_.observations(), 0, actions_.data(), rollout_);
  envs_.step(actions_.data());
  policy_->after_step(envs_, 0, rollout_);
}

}  // namespace irvic::sampling
