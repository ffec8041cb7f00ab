#include "common/methods/goal/goal_policy_net.h"

#include "common/models/init.h"
#include "common/models/observation.h"

namespace irvic::models {

GoalPolicyNetImpl::GoalPolicyNetImpl(const env::ObservationLayout& layout, int hidden, GoalPolicyInput input,
                                     GruInit gru_init)
    : layout_(layout), hidden_(hidden) {
  namespace nn = torch::nn;
  int view_features = layout.image_size;
  if (input == GoalPolicyInput::ConvTrunk) {
    trunk_ = register_module("trunk", ConvTrunk(env::kCellChannels, layout.view_size, hidden));
    view_features = hidden;
  }
  gru_ = register_module("gru", Gru(view_features + env::kNumDirections + 2, hidden, gru_init));
  actor_hidden_ = register_module("actor_hidden", nn::Linear(hidden, 128));
  actor_out_ = register_module("actor_out", nn::Linear(128, env::kNumActions));
  critic_hidden_ = register_module("critic_hidden", nn::Linear(hidden, 128));
  critic_out_ = register_module("critic_out", nn::Linear(128, 1));
  init_linear_normalized_rows(actor_hidden_);
  init_linear_normalized_rows(actor_out_, 0.01);
  init_linear_normalized_rows(critic_hidden_);
  init_linear_normalized_rows(critic_out_);
}

torch::Tensor GoalPolicyNetImpl::features(const torch::Tensor& obs) {
  const ObservationParts p = split_observation(obs, layout_);
  const auto view = trunk_ ? trunk_(p.image) : p.image.flatten(1);
  return torch::cat({view, p.direction, p.goal}, 1);
}

torch::Tensor GoalPolicyNetImpl::logits(const torch::Tensor& state) {
  return actor_out_(torch::tanh(actor_hidden_(state)));
}

torch::Tensor GoalPolicyNetImpl::value(const torch::Tensor& state) {
  return critic_out_(torch::tanh(critic_hidden_(state))).squeeze(-1);
}

}  // namespace irvic::models
