#include "common/methods/options/option_actor_policy.h"

#include <utility>

#include "common/inference/action_sampling.h"

namespace irvic::methods {
namespace {
namespace of = option_field;
}  // namespace

std::vector<rollout::FieldSpec> option_fields(const proto::OptionConfig& c) {
  using rollout::Axis;
  using rollout::ElementType;
  using rollout::ValueCheck;
  return {{of::kOption, ElementType::I32, Axis::Envs, {}, ValueCheck::Index, c.max_options()},
          {of::kNumOptions, ElementType::I32, Axis::Envs, {}, ValueCheck::Count, c.max_options() + 1},
          {of::kNoise, ElementType::F32, Axis::Steps, {c.z_dim()}, ValueCheck::Finite, 0, -100.0f, 100.0f}};  // N(0, 1)
}

OptionActorPolicy::OptionActorPolicy(const proto::RunConfig& config, int num_envs, uint64_t seed)
    : config_(config.method().options()),
      layout_(observation_layout(config)),
      num_envs_(num_envs),
      forward_(layout_, config_.hidden(), config_.z_dim(), config_.max_options()),
      signature_("options:" + forward_.signature()),
      num_options_(config_.initial_options()),
      state_(inference::Matrix::Zero(num_envs, config_.hidden())),
      one_hot_(inference::Matrix::Zero(num_envs, config_.max_options())),
      rng_(seed) {}

std::string OptionActorPolicy::model_signature() const { return signature_; }

void OptionActorPolicy::set_parameters(const ParameterView& params) {
  forward_.load(params.flat, params.size);
  num_options_ = static_cast<int>(find_array(params.state, kStateNumOptions).values.at(0));
  noise_ = find_array(params.state, kStateNoise).values.at(0) > 0.5f;
}

void OptionActorPolicy::begin_rollout(const env::VectorEnv&, rollout::Rollout& rollout) {
  auto* options = rollout.field(of::kOption).as<int32_t>();
  auto* ks = rollout.field(of::kNumOptions).as<int32_t>();
  one_hot_.setZero();
  state_.setZero();
  for (int i = 0; i < num_envs_; ++i) {
    if (config_.stratified_options()) {
      // Each block of K envs is a permutation of the K options (Fisher-Yates).
      const int in_block = i % num_options_;
      if (in_block == 0) {
        permutation_.resize(static_cast<size_t>(num_options_));
        for (int k = 0; k < num_options_; ++k) permutation_[k] = k;
        for (int k = num_options_ - 1; k > 0; --k) {
          std::swap(permutation_[k], permutation_[rng_.below(static_cast<uint32_t>(k + 1))]);
        }
      }
      options[i] = permutation_[in_block];
    } else {
      options[i] = static_cast<int32_t>(rng_.below(static_cast<uint32_t>(num_options_)));
    }
    ks[i] = num_options_;
    one_hot_(i, options[i]) = 1.0f;
  }
}

void OptionActorPolicy::act(const float* obs, int t, int32_t* actions, rollout::Rollout& rollout) {
  const int z_dim = config_.z_dim();
  float* noise = rollout.field(of::kNoise).as<float>() + static_cast<size_t>(t) * num_envs_ * z_dim;
  for (int k = 0; k < num_envs_ * z_dim; ++k) noise[k] = noise_ ? static_cast<float>(rng_.normal()) : 0.0f;
  forward_.step(obs, num_envs_, one_hot_, state_, noise, log_probs_);
  inference::sample_actions(log_probs_.data(), num_envs_, env::kNumActions, rng_, actions,
                            rollout.field(rollout::field::kBehaviourLogp).as<float>() +
                                static_cast<size_t>(t) * num_envs_);
}

}  // namespace irvic::methods
