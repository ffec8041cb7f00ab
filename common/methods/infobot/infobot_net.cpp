#include "common/methods/infobot/infobot_net.h"

#include "common/models/init.h"
#include "common/models/observation.h"

namespace irvic::models {

InfoBotNetImpl::InfoBotNetImpl(const env::ObservationLayout& layout, int hidden, int z_dim, GruInit gru_init)
    : layout_(layout), hidden_(hidden), z_dim_(z_dim) {
  namespace nn = torch::nn;
  trunk_ = register_module("trunk", ConvTrunk(env::kCellChannels, layout.view_size, hidden));
  gru_ = register_module("gru", Gru(hidden + env::kNumDirections, hidden, gru_init));
  z_hidden_ = register_module("z_hidden", nn::Linear(hidden + 2, 128));
  mu_ = register_module("mu", nn::Linear(128, z_dim));
  std_ = register_module("std", nn::Linear(128, z_dim));
  actor_hidden_ = register_module("actor_hidden", nn::Linear(hidden + z_dim, 128));
  actor_out_ = register_module("actor_out", nn::Linear(128, env::kNumActions));
  critic_hidden_ = register_module("critic_hidden", nn::Linear(hidden + z_dim, 128));
  critic_out_ = register_module("critic_out", nn::Linear(128, 1));
  init_linear_normalized_rows(z_hidden_);
  init_linear_normalized_rows(mu_);
  init_linear_normalized_rows(std_);
  init_linear_normalized_rows(actor_hidden_);
  init_linear_normalized_rows(actor_out_, 0.01);
  init_linear_normalized_rows(critic_hidden_);
  init_linear_normalized_rows(critic_out_);
}

torch::Tensor InfoBotNetImpl::features(const torch::Tensor& obs) {
  const ObservationParts p = split_observation(obs, layout_);
  return torch::cat({trunk_(p.image), p.direction}, 1);
}

torch::Tensor InfoBotNetImpl::goal(const torch::Tensor& obs) { return split_observation(obs, layout_).goal; }

Gaussian InfoBotNetImpl::encode(const torch::Tensor& state, const torch::Tensor& goal) {
  const auto u = torch::tanh(z_hidden_(torch::cat({state, goal}, -1)));
  return {mu_(u), torch::nn::functional::softplus(std_(u)) + 1e-6};
}

torch::Tensor InfoBotNetImpl::logits(const torch::Tensor& state, const torch::Tensor& z) {
  return actor_out_(torch::tanh(actor_hidden_(torch::cat({state, z}, -1))));
}

torch::Tensor InfoBotNetImpl::value(const torch::Tensor& state, const torch::Tensor& z) {
  return critic_out_(torch::tanh(critic_hidden_(torch::cat({state, z}, -1)))).squeeze(-1);
}

}  // namespace irvic::models
