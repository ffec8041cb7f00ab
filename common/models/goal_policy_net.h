#pragma once
// The goal-conditioned transfer policy pi_gamma(a | x_t, g_t)
// (shared/design/algorithm.md section 2): trunk + direction + goal vector ->
// GRU -> actor and critic heads (Linear + tanh).
#include <torch/torch.h>

#include "common/env/encoding.h"
#include "common/models/conv_trunk.h"
#include "common/models/gru.h"

namespace irvic::models {

class GoalPolicyNetImpl : public torch::nn::Module {
 public:
  GoalPolicyNetImpl(const env::ObservationLayout& layout, int hidden);

  // obs [N, layout.size] -> GRU input [N, hidden + 4 + 2]
  torch::Tensor features(const torch::Tensor& obs);
  torch::Tensor logits(const torch::Tensor& state);  // [..., hidden] -> [..., 7]
  torch::Tensor value(const torch::Tensor& state);   // [..., hidden] -> [...]
  Gru& gru() { return gru_; }
  int hidden() const { return hidden_; }

 private:
  env::ObservationLayout layout_;
  int hidden_;
  ConvTrunk trunk_{nullptr};
  Gru gru_{nullptr};
  torch::nn::Linear actor_hidden_{nullptr}, actor_out_{nullptr}, critic_hidden_{nullptr}, critic_out_{nullptr};
};
TORCH_MODULE(GoalPolicyNet);

}  // namespace irvic::models
