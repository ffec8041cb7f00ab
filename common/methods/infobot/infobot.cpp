#include "common/methods/infobot/infobot.h"

#include <nlohmann/json.hpp>
#include <algorithm>

#include "common/config/run_config.h"
#include "common/methods/a2c.h"
#include "common/models/option_measures.h"

namespace irvic::methods {
namespace {

namespace field = infobot_field;

}  // namespace

double infobot_beta_weight(const proto::InfoBotConfig& config, uint64_t env_steps) {
  if (env_steps < config.beta_delay_env_steps()) return 0.0;
  if (config.beta_ramp_env_steps() == 0) return 1.0;
  return std::min(1.0, static_cast<double>(env_steps - config.beta_delay_env_steps()) /
                           static_cast<double>(config.beta_ramp_env_steps()));
}

InfoBotLearner::InfoBotLearner(const proto::RunConfig& config, LearnerGroup* group)
    : seeded_(seed_torch(config.seed())),
      group_(group),
      a2c_(config.a2c()),
      config_(config.method().infobot()),
      layout_(observation_layout(config)),
      net_(layout_, config_.hidden(), config_.z_dim(), gru_init(config)),
      params_(*net_),
      optimizer_(params_, a2c_.lr(), a2c_.rmsprop_alpha(), a2c_.rmsprop_eps()) {}

std::vector<rollout::FieldSpec> InfoBotLearner::extra_fields() const { return infobot_fields(config_); }

std::string InfoBotLearner::model_signature() const { return "infobot:" + params_.signature(); }

Metrics InfoBotLearner::update(const Batch& batch) {
  const rollout::Rollout& d = batch.data;
  const int64_t T = d.num_steps();
  const int64_t B = d.num_envs();
  const int64_t Z = config_.z_dim();
  const BatchShare share = batch_share(group_, batch);
  const double beta = config_.beta() * infobot_beta_weight(config_, env_steps_);
  const auto obs = torch::from_blob(const_cast<float*>(batch.observations.data()), {(T + 1) * B, layout_.size});
  const auto h0 = field_tensor(d, field::kInitialState, torch::kFloat32, {B, config_.hidden()});
  const auto eps = field_tensor(d, field::kNoise, torch::kFloat32, {T, B, Z});
  const auto actions = field_tensor(d, rollout::field::kActions, torch::kUInt8, {T, B}).to(torch::kLong);
  const auto rewards = field_tensor(d, rollout::field::kRewards, torch::kFloat32, {T, B});
  const auto dones = field_tensor(d, rollout::field::kDones, torch::kUInt8, {T, B}).to(torch::kFloat32);
  const auto behaviour_logp = field_tensor(d, rollout::field::kBehaviourLogp, torch::kFloat32, {T, B});

  const auto keep = torch::cat({torch::ones({1, B}), 1.0 - dones}, 0).unsqueeze(-1);
  const auto features = net_->features(obs).view({T + 1, B, -1});
  const auto states = net_->gru()->sequence(features, h0, keep);  // [T+1, B, H]
  const auto goals = net_->goal(obs).view({T + 1, B, 2});
  const models::Gaussian g = net_->encode(states, goals);  // [T+1, B, Z]
  const auto kl = models::kl_to_standard_normal({g.mu.narrow(0, 0, T), g.sigma.narrow(0, 0, T)});  // [T, B]
  // The sampled z of the rollout for steps 0..T-1; the bootstrap value uses z's mean.
  const auto z = torch::cat({g.mu.narrow(0, 0, T) + g.sigma.narrow(0, 0, T) * eps, g.mu.narrow(0, T, 1)}, 0);
  const auto log_probs = torch::log_softmax(net_->logits(states.narrow(0, 0, T), z.narrow(0, 0, T)), -1);
  const auto values = net_->value(states, z);  // [T+1, B]
  const auto logp = log_probs.gather(-1, actions.unsqueeze(-1)).squeeze(-1);
  const auto entropy = -(log_probs.exp() * log_probs).sum(-1).mean();

  const auto shaped =
      config_.reward_scale() * rewards - beta * kl.detach() - a2c_.entropy_reward_alpha() * logp.detach();
  const ActorCriticLoss ac = actor_critic_loss(shaped, values, dones, logp, behaviour_logp, a2c_, {}, share);
  const auto kl_mean = kl.mean();
  const auto loss = actor_critic_objective(ac.policy_loss, ac.value_loss, entropy, a2c_) + beta * kl_mean;
  const float grad_norm = apply_loss(loss, params_, optimizer_, a2c_.max_grad_norm(), share);
  env_steps_ += static_cast<uint64_t>(T * share.global_envs);
  ++updates_;
  last_kl_ = kl_mean.item<double>();

  Metrics m = actor_critic_metrics(ac, entropy, grad_norm, logp, behaviour_logp);
  m.emplace_back("kl", last_kl_);
  m.emplace_back("beta", beta);
  return m;
}

bool InfoBotLearner::artifact_improved(std::string* description) {
  if (infobot_beta_weight(config_, env_steps_) < 1.0 || updates_ % 50 != 0) return false;
  *description = nlohmann::json{{"update", updates_},
                                 {"env_steps", env_steps_},
                                 {"beta", config_.beta()},
                                 {"kl", last_kl_},
                                 {"objective", "infobot"}}
                     .dump();
  return true;
}

MethodState InfoBotLearner::checkpoint_state() const {
  MethodState s;
  save_rmsprop(optimizer_, s);
  s.add_count("infobot.env_steps", env_steps_);
  s.add_count("infobot.updates", updates_);
  return s;
}

void InfoBotLearner::restore(const std::vector<float>& parameters, const MethodState& state) {
  params_.load(parameters.data(), static_cast<int64_t>(parameters.size()));
  restore_rmsprop(optimizer_, state, params_.size());
  if (state.find_count("infobot.env_steps")) {
    env_steps_ = state.count("infobot.env_steps");
    updates_ = state.count("infobot.updates");
    return;
  }
  const auto& c = state.array("infobot.counters").values;  // before typed state: two packed counts
  if (c.size() != 4) throw std::invalid_argument("checkpoint: bad InfoBot counters");
  env_steps_ = rollout::read_count(&c[0]);
  updates_ = rollout::read_count(&c[2]);
}

}  // namespace irvic::methods
