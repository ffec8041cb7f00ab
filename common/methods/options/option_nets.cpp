#include "common/methods/options/option_nets.h"

#include "common/models/init.h"
#include "common/models/observation.h"

namespace irvic::models {

OptionEncoderImpl::OptionEncoderImpl(const env::ObservationLayout& layout, int hidden, int z_dim, int max_options,
                                     GruInit gru_init)
    : layout_(layout), hidden_(hidden) {
  namespace nn = torch::nn;
  trunk_ = register_module("trunk", ConvTrunk(env::kCellChannels, layout.view_size, hidden));
  gru_ = register_module("gru", Gru(hidden + env::kNumDirections + max_options, hidden, gru_init));
  hidden_layer_ = register_module("hidden", nn::Linear(hidden, 128));
  mu_ = register_module("mu", nn::Linear(128, z_dim));
  std_ = register_module("std", nn::Linear(128, z_dim));
  init_linear_normalized_rows(hidden_layer_);
  init_linear_normalized_rows(mu_);
  init_linear_normalized_rows(std_);
}

torch::Tensor OptionEncoderImpl::inputs(const torch::Tensor& obs, const torch::Tensor& option_one_hot) {
  const ObservationParts p = split_observation(obs, layout_);
  return torch::cat({trunk_(p.image), p.direction, option_one_hot}, 1);
}

Gaussian OptionEncoderImpl::head(const torch::Tensor& state) {
  const auto u = torch::tanh(hidden_layer_(state));
  return {mu_(u), torch::nn::functional::softplus(std_(u)) + 1e-6};
}

ReactivePolicyImpl::ReactivePolicyImpl(const env::ObservationLayout& layout, int hidden, int z_dim, double init_scale)
    : layout_(layout) {
  namespace nn = torch::nn;
  trunk_ = register_module("trunk", ConvTrunk(env::kCellChannels, layout.view_size, hidden));
  const int in = hidden + env::kNumDirections + z_dim;
  actor_hidden_ = register_module("actor_hidden", nn::Linear(in, 128));
  actor_out_ = register_module("actor_out", nn::Linear(128, env::kNumActions));
  critic_hidden_ = register_module("critic_hidden", nn::Linear(in, 128));
  critic_out_ = register_module("critic_out", nn::Linear(128, 1));
  init_linear_normalized_rows(actor_hidden_);
  init_linear_normalized_rows(actor_out_, init_scale);
  init_linear_normalized_rows(critic_hidden_);
  init_linear_normalized_rows(critic_out_);
}

torch::Tensor ReactivePolicyImpl::features(const torch::Tensor& obs) {
  const ObservationParts p = split_observation(obs, layout_);
  return torch::cat({trunk_(p.image), p.direction}, 1);
}

torch::Tensor ReactivePolicyImpl::logits(const torch::Tensor& features, const torch::Tensor& z) {
  return actor_out_(torch::tanh(actor_hidden_(torch::cat({features, z}, -1))));
}

torch::Tensor ReactivePolicyImpl::value(const torch::Tensor& features, const torch::Tensor& z) {
  const auto in = torch::cat({features.detach(), z.detach()}, -1);
  return critic_out_(torch::tanh(critic_hidden_(in))).squeeze(-1);
}

OptionAgentImpl::OptionAgentImpl(const env::ObservationLayout& layout, int hidden, int z_dim, int max_options,
                                 double policy_init_scale, GruInit gru_init) {
  encoder = register_module("encoder", OptionEncoder(layout, hidden, z_dim, max_options, gru_init));
  policy = register_module("policy", ReactivePolicy(layout, hidden, z_dim, policy_init_scale));
}

OptionInferenceImpl::OptionInferenceImpl(int positions, int hidden, int max_options) {
  namespace nn = torch::nn;
  embed_ = register_module("embed", nn::Linear(2, hidden));
  hidden1_ = register_module("hidden1", nn::Linear(positions * hidden, hidden));
  hidden2_ = register_module("hidden2", nn::Linear(hidden, hidden));
  out_ = register_module("out", nn::Linear(hidden, max_options));
}

torch::Tensor OptionInferenceImpl::logits(const std::vector<torch::Tensor>& xy) {
  std::vector<torch::Tensor> parts;
  for (const auto& p : xy) parts.push_back(torch::tanh(embed_(p)));
  auto h = torch::elu(hidden1_(torch::cat(parts, -1)));
  h = torch::elu(hidden2_(h));
  return out_(h);
}

void swap_option_slices(const torch::Tensor& t, int64_t dim, int64_t a, int64_t b) {
  torch::NoGradGuard no_grad;
  const auto keep = t.select(dim, a).clone();
  t.select(dim, a).copy_(t.select(dim, b));
  t.select(dim, b).copy_(keep);
}

torch::Tensor masked_log_softmax(const torch::Tensor& logits, int k) {
  const int64_t slots = logits.size(-1);
  if (k >= slots) return torch::log_softmax(logits, -1);
  const auto mask = torch::arange(slots, logits.options().dtype(torch::kLong)) >= k;
  return torch::log_softmax(logits.masked_fill(mask, -std::numeric_limits<float>::infinity()), -1);
}

}  // namespace irvic::models
