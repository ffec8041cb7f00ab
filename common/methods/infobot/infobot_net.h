#pragma once
// InfoBot's network (shared/design/algorithm.md section 2): a recurrent state
// encoder (trunk + direction -> GRU) that never sees the goal; a z-encoder
// p(z | h_t, goal) -> Gaussian, the goal's only way in (the bottleneck whose
// KL to N(0, I) is the transfer bonus); actor and critic on [h_t, z_t].
#include <torch/torch.h>

#include "common/env/encoding.h"
#include "common/models/conv_trunk.h"
#include "common/models/gaussian.h"
#include "common/models/gru.h"

namespace irvic::models {

class InfoBotNetImpl : public torch::nn::Module {
 public:
  InfoBotNetImpl(const env::ObservationLayout& layout, int hidden, int z_dim, GruInit gru_init = GruInit::Uniform);
  // trunk(x) + direction: the GRU's input, [N, hidden + 4]
  torch::Tensor features(const torch::Tensor& obs);
  // The goal vector of the observations, [N, 2].
  torch::Tensor goal(const torch::Tensor& obs);
  Gaussian encode(const torch::Tensor& state, const torch::Tensor& goal);
  torch::Tensor logits(const torch::Tensor& state, const torch::Tensor& z);
  torch::Tensor value(const torch::Tensor& state, const torch::Tensor& z);
  Gru& gru() { return gru_; }
  int hidden() const { return hidden_; }
  int z_dim() const { return z_dim_; }

 private:
  env::ObservationLayout layout_;
  int hidden_, z_dim_;
  ConvTrunk trunk_{nullptr};
  Gru gru_{nullptr};
  torch::nn::Linear z_hidden_{nullptr}, mu_{nullptr}, std_{nullptr};
  torch::nn::Linear actor_hidden_{nullptr}, actor_out_{nullptr}, critic_hidden_{nullptr}, critic_out_{nullptr};
};
TORCH_MODULE(InfoBotNet);

}  // namespace irvic::models
