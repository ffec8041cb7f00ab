#pragma once
// The actor's half of the goal policy (goal_policy_net.h) without LibTorch:
// trunk or flattened view + direction + goal vector -> GRU -> actor head ->
// log pi, in Eigen, from the same flat parameters the learner sends. The
// critic is the learner's alone; its parameters are skipped.
#include <cstdint>
#include <string>

#include "common/env/encoding.h"
#include "common/inference/conv_trunk.h"
#include "common/inference/layers.h"

namespace irvic::inference {

class GoalPolicyForward {
 public:
  // conv_trunk: GoalPolicyInput::ConvTrunk (else Flat).
  GoalPolicyForward(const env::ObservationLayout& layout, int hidden, bool conv_trunk);
  // GoalPolicyNet's FlatParameters signature (its critic included).
  std::string signature() const;
  // flat: GoalPolicyNet's FlatParameters values (n floats, checked).
  void load(const float* flat, int64_t n);
  // obs [N, layout.size]; h [N, hidden], advanced one step in place;
  // log_probs <- [N, kNumActions].
  void step(const float* obs, int64_t n, Matrix& h, Matrix& log_probs);
  int hidden() const { return hidden_; }

 private:
  env::ObservationLayout layout_;
  int hidden_;
  bool conv_trunk_;
  int view_features_;
  ConvTrunk trunk_;  // unused with the flat input
  GruCell gru_;
  Linear actor_hidden_, actor_out_;
  Matrix trunk_out_, features_, actor_hidden_out_;
};

}  // namespace irvic::inference
