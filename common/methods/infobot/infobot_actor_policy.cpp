#include "common/methods/infobot/infobot_actor_policy.h"

#include <cstring>

#include "common/inference/action_sampling.h"

namespace irvic::methods {

std::vector<rollout::FieldSpec> infobot_fields(const proto::InfoBotConfig& c) {
  // A GRU state (|h| <= 1) and standard normal noise.
  return {{infobot_field::kInitialState, rollout::ElementType::F32, rollout::Axis::Envs, {c.hidden()},
           rollout::ValueCheck::Finite, 0, -1.5f, 1.5f},
          {infobot_field::kNoise, rollout::ElementType::F32, rollout::Axis::Steps, {c.z_dim()}, rollout::ValueCheck::Finite, 0,
           -100.0f, 100.0f}};
}

InfoBotActorPolicy::InfoBotActorPolicy(const proto::RunConfig& config, int num_envs, uint64_t seed)
    : layout_(observation_layout(config)),
      num_envs_(num_envs),
      forward_(layout_, config.method().infobot().hidden(), config.method().infobot().z_dim()),
      signature_("infobot:" + forward_.signature()),
      state_(inference::Matrix::Zero(num_envs, config.method().infobot().hidden())),
      rng_(seed) {}

std::vector<rollout::FieldSpec> InfoBotActorPolicy::extra_fields() const {
  proto::InfoBotConfig c;
  c.set_hidden(forward_.hidden());
  c.set_z_dim(forward_.z_dim());
  return infobot_fields(c);
}

std::string InfoBotActorPolicy::model_signature() const { return signature_; }

void InfoBotActorPolicy::set_parameters(const ParameterView& params) { forward_.load(params.flat, params.size); }

void InfoBotActorPolicy::begin_rollout(const env::VectorEnv&, rollout::Rollout& rollout) {
  std::memcpy(rollout.field(infobot_field::kInitialState).bytes.data(), state_.data(),
              sizeof(float) * static_cast<size_t>(state_.size()));
}

void InfoBotActorPolicy::act(const float* obs, int t, int32_t* actions, rollout::Rollout& rollout) {
  const int z_dim = forward_.z_dim();
  float* noise = rollout.field(infobot_field::kNoise).as<float>() + static_cast<size_t>(t) * num_envs_ * z_dim;
  for (int k = 0; k < num_envs_ * z_dim; ++k) noise[k] = static_cast<float>(rng_.normal());
  forward_.step(obs, num_envs_, state_, noise, log_probs_);
  inference::sample_actions(log_probs_.data(), num_envs_, env::kNumActions, rng_, actions,
                            rollout.field(rollout::field::kBehaviourLogp).as<float>() +
                                static_cast<size_t>(t) * num_envs_);
}

void InfoBotActorPolicy::after_step(const env::VectorEnv& envs, int, rollout::Rollout&) {
  for (int i = 0; i < num_envs_; ++i) {
    if (envs.done()[i]) state_.row(i).setZero();
  }
}

}  // namespace irvic::methods
