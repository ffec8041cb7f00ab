#include "common/methods/a2c.h"

#include <cstring>
#include <stdexcept>

#include <cmath>
#include <limits>

namespace irvic::methods {

int seed_torch(uint64_t seed) {
  torch::manual_seed(seed);
  return 0;
}

torch::Tensor gae(const torch::Tensor& rewards, const torch::Tensor& values, const torch::Tensor& dones, double gamma,
                  double lambda) {
  torch::NoGradGuard no_grad;
  const int64_t steps = rewards.size(0);
  const torch::Tensor not_done = 1.0 - dones;
  const torch::Tensor deltas = rewards + gamma * values.narrow(0, 1, steps) * not_done - values.narrow(0, 0, steps);
  torch::Tensor advantages = torch::empty_like(rewards);
  torch::Tensor running = torch::zeros_like(rewards[0]);
  for (int64_t t = steps - 1; t >= 0; --t) {
    running = deltas[t] + gamma * lambda * not_done[t] * running;
    advantages[t] = running;
  }
  return advantages;
}

BatchShare batch_share(LearnerGroup* group, const Batch& batch) {
  BatchShare share;
  share.group = group;
  share.envs = static_cast<double>(batch.data.num_envs());
  share.global_envs = static_cast<double>(batch.global_envs);
  return share;
}

torch::Tensor normalize_per_step(const torch::Tensor& x, const BatchShare& share) {
  if (!share.group) {
    const auto mean = x.mean(1, true);
    const auto std = x.std(1, /*unbiased=*/false, true);
    return (x - mean) / (std + 1e-8);
  }
  torch::NoGradGuard no_grad;
  // Sums of x and x^2 per step over every rank's envs, in double: the
  // variance is their difference.
  const auto xd = x.to(torch::kFloat64);
  auto sums = torch::stack({xd.sum(1), xd.pow(2).sum(1)}).contiguous();  // [2, T]
  share.group->sum(sums.data_ptr<double>(), sums.numel());
  const auto mean = sums[0] / share.global_envs;
  const auto var = (sums[1] / share.global_envs - mean.pow(2)).clamp_min(0.0);
  return ((xd - mean.unsqueeze(1)) / (var.sqrt().unsqueeze(1) + 1e-8)).to(x.scalar_type());
}

torch::Tensor truncated_importance_weights(const torch::Tensor& logp, const torch::Tensor& behaviour_logp,
                                           double clip) {
  torch::NoGradGuard no_grad;
  if (clip <= 0) return torch::ones_like(logp);
  return torch::exp(logp.detach() - behaviour_logp).clamp_max(clip);
}

VTrace vtrace(const torch::Tensor& rewards, const torch::Tensor& values, const torch::Tensor& dones,
              const torch::Tensor& log_ratio, double gamma, double lambda, double rho_clip, double c_clip) {
  torch::NoGradGuard no_grad;
  const int64_t steps = rewards.size(0);
  const torch::Tensor ratio = torch::exp(log_ratio);
  const torch::Tensor discount = gamma * (1.0 - dones);
  VTrace v;
  v.rhos = ratio.clamp_max(rho_clip);
  const torch::Tensor cs = lambda * ratio.clamp_max(c_clip);
  const torch::Tensor now = values.narrow(0, 0, steps), next = values.narrow(0, 1, steps);
  const torch::Tensor deltas = v.rhos * (rewards + discount * next - now);
  torch::Tensor vs_minus_v = torch::empty_like(rewards);
  torch::Tensor running = torch::zeros_like(rewards[0]);
  for (int64_t t = steps - 1; t >= 0; --t) {
    running = deltas[t] + discount[t] * cs[t] * running;
    vs_minus_v[t] = running;
  }
  v.vs = vs_minus_v + now;
  const torch::Tensor vs_next = torch::cat({v.vs.narrow(0, 1, steps - 1), values.narrow(0, steps, 1)}, 0);
  v.policy_advantages = rewards + discount * vs_next - now;
  return v;
}

torch::Tensor field_tensor(const rollout::Rollout& r, const std::string& name, torch::ScalarType type,
                           std::vector<int64_t> shape) {
  return torch::from_blob(const_cast<uint8_t*>(r.field(name).bytes.data()), shape, torch::TensorOptions(type));
}

ActorCriticLoss actor_critic_loss(const torch::Tensor& shaped, const torch::Tensor& values, const torch::Tensor& dones,
                                  const torch::Tensor& logp, const torch::Tensor& behaviour_logp,
                                  const proto::A2CConfig& a2c, const torch::Tensor& loss_mask,
                                  const BatchShare& share) {
  const int64_t T = shaped.size(0);
  ActorCriticLoss l;
  torch::Tensor advantages, returns;
  if (a2c.off_policy_correction() == proto::A2CConfig::VTRACE) {
    const VTrace v = vtrace(shaped, values.detach(), dones, logp.detach() - behaviour_logp, a2c.gamma(),
                            a2c.gae_lambda(), a2c.importance_clip(), a2c.trace_clip());
    advantages = v.policy_advantages;
    returns = v.vs;
    l.weights = v.rhos;
  } else {
    advantages = gae(shaped, values.detach(), dones, a2c.gamma(), a2c.gae_lambda());
    returns = advantages + values.narrow(0, 0, T).detach();
    l.weights = truncated_importance_weights(logp, behaviour_logp, a2c.importance_clip());
  }
  const auto policy_advantages = a2c.normalize_advantages() ? normalize_per_step(advantages, share) : advantages;
  auto policy_terms = l.weights * policy_advantages * logp;
  auto value_terms = (returns - values.narrow(0, 0, T)).pow(2);
  if (loss_mask.defined()) {
    policy_terms = policy_terms * loss_mask;
    value_terms = value_terms * loss_mask;
  }
  l.policy_loss = -policy_terms.mean();
  l.value_loss = value_terms.mean();
  return l;
}

torch::Tensor actor_critic_objective(const torch::Tensor& policy_loss, const torch::Tensor& value_loss,
                                     const torch::Tensor& entropy, const proto::A2CConfig& a2c) {
  return policy_loss + a2c.value_loss_coef() * value_loss - a2c.entropy_loss_coef() * entropy;
}

bool finite_step(const torch::Tensor& loss, const std::vector<float>& grad_norms) {
  if (!std::isfinite(loss.item<double>())) return false;
  for (float n : grad_norms) {
    if (!std::isfinite(n)) return false;
  }
  return true;
}

float apply_loss(const torch::Tensor& loss, models::FlatParameters& params, models::FlatRmsProp& optimizer,
                 float max_norm, const BatchShare& share) {
  params.zero_grad();
  loss.backward();
  if (share.group) {
    // A rank whose loss is not finite poisons the sum: every rank skips.
    if (!std::isfinite(loss.item<double>())) {
      params.grads().fill_(std::numeric_limits<float>::quiet_NaN());
    } else {
      params.grads().mul_(share.weight());
    }
    share.group->sum(params.grads().data_ptr<float>(), params.grads().numel());
  }
  const float grad_norm = params.clip_grad_norm(max_norm);
  if (!finite_step(loss, {grad_norm})) {
    params.zero_grad();
    return std::numeric_limits<float>::quiet_NaN();
  }
  optimizer.step();
  return grad_norm;
}

Metrics actor_critic_metrics(const ActorCriticLoss& loss, const torch::Tensor& entropy, float grad_norm,
                             const torch::Tensor& logp, const torch::Tensor& behaviour_logp) {
  return {{"policy_loss", loss.policy_loss.item<double>()},
          {"value_loss", loss.value_loss.item<double>()},
          {"entropy", entropy.item<double>()},
          {"grad_norm", grad_norm},
          {"importance_weight", loss.weights.mean().item<double>()},
          // |log pi - log mu|: 0 up to rounding when the rollout is on-policy.
          {"logp_gap", (logp.detach() - behaviour_logp).abs().mean().item<double>()},
          {kUpdateSkipped, std::isfinite(grad_norm) ? 0.0 : 1.0}};
}

void save_rmsprop(const models::FlatRmsProp& optimizer, rollout::MethodState& state) {
  const auto& sq = const_cast<models::FlatRmsProp&>(optimizer).square_avg();
  state.add_array("rmsprop.square_avg", sq.data_ptr<float>(), sq.numel());
}

void restore_rmsprop(models::FlatRmsProp& optimizer, const rollout::MethodState& state, int64_t parameter_count) {
  const rollout::NamedArray& sq = state.array("rmsprop.square_avg");
  if (static_cast<int64_t>(sq.values.size()) != parameter_count) {
    throw std::invalid_argument("checkpoint optimizer state does not match the model size");
  }
  std::memcpy(optimizer.square_avg().data_ptr<float>(), sq.values.data(), sizeof(float) * sq.values.size());
}

}  // namespace irvic::methods
