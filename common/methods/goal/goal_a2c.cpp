#include "common/methods/goal/goal_a2c.h"

#include <algorithm>

#include "common/config/run_config.h"
#include "common/methods/a2c.h"

namespace irvic::methods {
namespace {
models::GoalPolicyInput goal_input(const proto::RunConfig& config) {
  return config.method().goal().input() == proto::GoalPolicyConfig::FLAT ? models::GoalPolicyInput::Flat
                                                                         : models::GoalPolicyInput::ConvTrunk;
}
}  // namespace

GoalLearner::GoalLearner(const proto::RunConfig& config, LearnerGroup* group)
    : seeded_(seed_torch(config.seed())),
      group_(group),
      a2c_(config.a2c()),
      total_env_steps_(config.runtime().total_env_steps()),
      reward_scale_(config.method().goal().reward_scale()),
      layout_(observation_layout(config)),
      net_(layout_, config.method().goal().hidden(), goal_input(config), gru_init(config)),
      params_(*net_),
      optimizer_(params_, a2c_.lr(), a2c_.rmsprop_alpha(), a2c_.rmsprop_eps()) {}

std::vector<rollout::FieldSpec> GoalLearner::extra_fields() const { return goal_fields(net_->hidden()); }

std::string GoalLearner::model_signature() const { return "goal_a2c:" + params_.signature(); }

Metrics GoalLearner::update(const Batch& batch) {
  const rollout::Rollout& d = batch.data;
  const int64_t T = d.num_steps();
  const int64_t B = d.num_envs();
  const BatchShare share = batch_share(group_, batch);
  const auto obs = torch::from_blob(const_cast<float*>(batch.observations.data()), {(T + 1) * B, layout_.size});
  const auto h0 = field_tensor(d, kInitialState, torch::kFloat32, {B, net_->hidden()});
  const auto actions = field_tensor(d, rollout::field::kActions, torch::kUInt8, {T, B}).to(torch::kLong);
  const auto rewards = field_tensor(d, rollout::field::kRewards, torch::kFloat32, {T, B});
  const auto dones = field_tensor(d, rollout::field::kDones, torch::kUInt8, {T, B}).to(torch::kFloat32);
  const auto behaviour_logp = field_tensor(d, rollout::field::kBehaviourLogp, torch::kFloat32, {T, B});
  const auto bonus = field_tensor(d, kExplorationBonus, torch::kFloat32, {T, B});

  // keep[t] zeroes the state where an episode started: after a done at t - 1.
  const auto keep = torch::cat({torch::ones({1, B}), 1.0 - dones}, 0).unsqueeze(-1);
  const auto features = net_->features(obs).view({T + 1, B, -1});
  const auto states = net_->gru()->sequence(features, h0, keep);  // [T+1, B, H]
  const auto log_probs = torch::log_softmax(net_->logits(states.narrow(0, 0, T)), -1);  // [T, B, A]
  const auto values = net_->value(states);                                               // [T+1, B]
  const auto logp = log_probs.gather(-1, actions.unsqueeze(-1)).squeeze(-1);            // [T, B]
  const auto entropy = -(log_probs.exp() * log_probs).sum(-1).mean();

  const auto shaped = reward_scale_ * rewards + bonus - a2c_.entropy_reward_alpha() * logp.detach();
  torch::Tensor loss_mask;
  if (a2c_.mask_first_step_loss()) {
    // Step t begins an episode where step t - 1 ended one (step 0: as the actor recorded).
    const auto starts = field_tensor(d, kStartsEpisode, torch::kUInt8, {1, B}).to(torch::kFloat32);
    loss_mask = 1.0 - torch::cat({starts, dones.narrow(0, 0, T - 1)}, 0);
  }
  const ActorCriticLoss ac = actor_critic_loss(shaped, values, dones, logp, behaviour_logp, a2c_, loss_mask, share);
  const auto loss = actor_critic_objective(ac.policy_loss, ac.value_loss, entropy, a2c_);
  if (a2c_.linear_lr_decay()) {
    const double left = 1.0 - static_cast<double>(env_steps_) / static_cast<double>(total_env_steps_);
    optimizer_.set_lr(a2c_.lr() * std::max(0.0, left));
  }
  const float grad_norm = apply_loss(loss, params_, optimizer_, a2c_.max_grad_norm(), share);
  env_steps_ += static_cast<uint64_t>(T * share.global_envs);

  Metrics m = actor_critic_metrics(ac, entropy, grad_norm, logp, behaviour_logp);
  m.emplace_back("value_mean", values.mean().item<double>());
  m.emplace_back("bonus_mean", bonus.mean().item<double>());
  m.emplace_back("lr", optimizer_.lr());
  return m;
}

MethodState GoalLearner::checkpoint_state() const {
  MethodState s;
  save_rmsprop(optimizer_, s);
  s.add_count("goal.env_steps", env_steps_);
  return s;
}

void GoalLearner::restore(const std::vector<float>& parameters, const MethodState& state) {
  params_.load(parameters.data(), static_cast<int64_t>(parameters.size()));
  restore_rmsprop(optimizer_, state, params_.size());
  if (state.find_count("goal.env_steps")) {
    env_steps_ = state.count("goal.env_steps");
  } else if (const NamedArray* packed = state.find_array("goal.counters")) {  // before typed state
    if (packed->values.size() != 2) throw std::invalid_argument("checkpoint: bad goal counters");
    env_steps_ = rollout::read_count(packed->values.data());
  } else {
    env_steps_ = 0;  // checkpoints from before the counter: the decay restarts
  }
}

}  // namespace irvic::methods
