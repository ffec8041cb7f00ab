#pragma once
// The goal-conditioned transfer policy pi_gamma(a | x_t, g_t)
// (shared/design/algorithm.md section 2): [trunk(view) or the flattened
// one-hot view] + direction + goal vector -> GRU -> actor and critic heads
// (Linear + tanh).
#include <torch/torch.h>

#include "common/env/encoding.h"
#include "common/models/conv_trunk.h"
#include "common/models/gru.h"

namespace irvic::models {

enum class GoalPolicyInput {
  ConvTrunk,  // conv trunk (Linear to hidden) of the view
  Flat,       // the one-hot view itself, flattened (the authors' transfer policy)
};

class GoalPolicyNetImpl : public torch::nn::Module {
 public:
  GoalPolicyNetImpl(const env::ObservationLayout& layout, int hidden, GoalPolicyInput input = GoalPolicyInput::ConvTrunk,
                    GruInit gru_init = GruInit::Uniform);

  // obs [N, layout.size] -> GRU input [N, (hidden or image size) + 4 + 2]
  torch::Tensor features(const torch::Tensor& obs);
  torch::Tensor logits(const torch::Tensor& state);  // [..., hidden] -> [..., 7]
  torch::Tensor value(const torch::Tensor& state);   // [..., hidden] -> [...]
  Gru& gru() { return gru_; }
  int hidden() const { return hidden_; }

 private:
  env::ObservationLayout layout_;
  int hidden_;
  ConvTrunk trunk_{nullptr};  // empty with GoalPolicyInput::Flat
  Gru gru_{nullptr};
  torch::nn::Linear actor_hidden_{nullptr}, actor_out_{nullptr}, critic_hidden_{nullptr}, critic_out_{nullptr};
};
TORCH_MODULE(GoalPolicyNet);

}  // namespace irvic::models
