#include "common/methods/goal/goal_policy_forward.h"

#include "common/env/geometry.h"

namespace irvic::inference {
namespace {
constexpr int kActorHidden = 128;  // goal_policy_net.cpp's head width
}

GoalPolicyForward::GoalPolicyForward(const env::ObservationLayout& layout, int hidden, bool conv_trunk)
    : layout_(layout), hidden_(hidden), conv_trunk_(conv_trunk) {
  view_features_ = conv_trunk ? hidden : layout.image_size;
  if (conv_trunk) trunk_ = ConvTrunk(env::kCellChannels, layout.view_size, hidden);
}

std::string GoalPolicyForward::signature() const {
  SignatureBuilder s;
  if (conv_trunk_) trunk_.describe(s, "trunk");
  s.gru("gru", view_features_ + env::kNumDirections + 2, hidden_);
  s.linear("actor_hidden", hidden_, kActorHidden);
  s.linear("actor_out", kActorHidden, env::kNumActions);
  s.linear("critic_hidden", hidden_, kActorHidden);
  s.linear("critic_out", kActorHidden, 1);
  return s.str();
}

void GoalPolicyForward::load(const float* flat, int64_t n) {
  ParameterReader reader(flat, n, "goal policy");
  if (conv_trunk_) trunk_.read(reader);
  gru_.read(reader, view_features_ + env::kNumDirections + 2, hidden_);
  actor_hidden_.read(reader, hidden_, kActorHidden);
  actor_out_.read(reader, kActorHidden, env::kNumActions);
  reader.skip(static_cast<int64_t>(kActorHidden) * hidden_ + kActorHidden + kActorHidden + 1);  // the critic
  reader.finish();
}

void GoalPolicyForward::step(const float* obs, int64_t n, Matrix& h, Matrix& log_probs) {
  const ConstMatrixMap x(obs, n, layout_.size);
  features_.resize(n, view_features_ + env::kNumDirections + 2);
  if (conv_trunk_) {
    trunk_.forward(obs + layout_.image_offset, n, layout_.size, trunk_out_);
    features_.leftCols(view_features_) = trunk_out_;
  } else {
    features_.leftCols(view_features_) = x.middleCols(layout_.image_offset, layout_.image_size);
  }
  features_.middleCols(view_features_, env::kNumDirections) = x.middleCols(layout_.direction_offset, env::kNumDirections);
  features_.rightCols(2) = x.middleCols(layout_.goal_offset, 2);
  gru_.step(features_, h);
  actor_hidden_.forward(h, actor_hidden_out_);
  actor_hidden_out_ = actor_hidden_out_.array().tanh();
  actor_out_.forward(actor_hidden_out_, log_probs);
  log_softmax_rows(log_probs);
}

}  // namespace irvic::inference
