#include "common/methods/goal/goal_actor_policy.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "common/inference/action_sampling.h"
#include "common/methods/registry.h"

namespace irvic::methods {
namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

// A GRU state is a convex mix of tanh outputs: |h| <= 1. Bonuses are O(1)
// (count 1/sqrt(n), models' rescaled to mean 1); 1e6 only bars the extreme.
std::vector<rollout::FieldSpec> goal_fields(int hidden) {
  return {{kInitialState, rollout::ElementType::F32, rollout::Axis::Envs, {hidden}, rollout::ValueCheck::Finite, 0,
           -1.5f, 1.5f},
          {kExplorationBonus, rollout::ElementType::F32, rollout::Axis::Steps, {}, rollout::ValueCheck::Finite, 0,
           -1e6f, 1e6f},
          {kStartsEpisode, rollout::ElementType::U8, rollout::Axis::Envs, {}, rollout::ValueCheck::Flag}};
}

GoalActorPolicy::GoalActorPolicy(const proto::RunConfig& config, int num_envs, uint64_t seed,
                                 const bonus::FrozenModel* frozen)
    : layout_(observation_layout(config)),
      num_envs_(num_envs),
      forward_(layout_, config.method().goal().hidden(), config.method().goal().input() != proto::GoalPolicyConfig::FLAT),
      signature_("goal_a2c:" + forward_.signature()),
      state_(inference::Matrix::Zero(num_envs, config.method().goal().hidden())),
      starts_episode_(static_cast<size_t>(num_envs), 1),
      rng_(seed) {
  const proto::BonusConfig& b = config.method().goal().bonus();
  if (b.kind() != proto::BonusConfig::NONE) {
    bonus_ = std::make_unique<bonus::ExplorationBonus>(b, make_state_bonus_model(b, frozen, layout_));
  }
}

std::vector<rollout::FieldSpec> GoalActorPolicy::extra_fields() const { return goal_fields(forward_.hidden()); }

std::string GoalActorPolicy::model_signature() const { return signature_; }

void GoalActorPolicy::set_parameters(const ParameterView& params) { forward_.load(params.flat, params.size); }

void GoalActorPolicy::begin_rollout(const env::VectorEnv& envs, rollout::Rollout& rollout) {
  if (bonus_ && !bonus_->started()) bonus_->start(envs);
  std::memcpy(rollout.field(kInitialState).bytes.data(), state_.data(), sizeof(float) * static_cast<size_t>(state_.size()));
  std::memcpy(rollout.field(kStartsEpisode).bytes.data(), starts_episode_.data(), starts_episode_.size());
}

void GoalActorPolicy::act(const float* obs, int t, int32_t* actions, rollout::Rollout& rollout) {
  if (bonus_) {
    const auto t0 = Clock::now();
    bonus_->before_step(obs, num_envs_);
    bonus_s_ += seconds_since(t0);
  }
  forward_.step(obs, num_envs_, state_, log_probs_);
  inference::sample_actions(log_probs_.data(), num_envs_, env::kNumActions, rng_, actions,
                            rollout.field(rollout::field::kBehaviourLogp).as<float>() +
                                static_cast<size_t>(t) * num_envs_);
}

void GoalActorPolicy::after_step(const env::VectorEnv& envs, int t, rollout::Rollout& rollout) {
  float* bonus = rollout.field(kExplorationBonus).as<float>() + static_cast<size_t>(t) * num_envs_;
  if (bonus_) {
    const auto t0 = Clock::now();
    bonus_->after_step(envs, bonus);
    bonus_s_ += seconds_since(t0);
  } else {
    std::fill(bonus, bonus + num_envs_, 0.0f);
  }
  for (int i = 0; i < num_envs_; ++i) {
    starts_episode_[i] = envs.done()[i];
    if (envs.done()[i]) state_.row(i).setZero();
  }
}

BonusCosts GoalActorPolicy::bonus_costs() const {
  return {bonus_s_, bonus_ ? bonus_->cache_counts() : bonus::BonusCacheCounts{}};
}

}  // namespace irvic::methods
