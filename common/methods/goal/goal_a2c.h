#pragma once
// The goal-conditioned transfer policy trained with A2C
// (shared/design/algorithm.md section 4): recurrent, goal vector input,
// reward scale * R_e plus the exploration bonus (which actors compute, from a
// frozen model the learner serves) minus the max-entropy term. The learner's
// half; the actor's is goal_actor_policy.h.
#include <torch/torch.h>

#include "common/methods/goal/goal_actor_policy.h"
#include "common/methods/goal/goal_policy_net.h"
#include "common/methods/method.h"
#include "common/models/flat_parameters.h"

namespace irvic::methods {

class GoalLearner final : public LearnerMethod {
 public:
  // `group`: the other data-parallel learners (nullptr: this one alone).
  explicit GoalLearner(const proto::RunConfig& config, LearnerGroup* group = nullptr);
  std::vector<rollout::FieldSpec> extra_fields() const override;
  std::string model_signature() const override;
  const float* parameters() const override { return params_.data(); }
  int64_t parameter_count() const override { return params_.size(); }
  std::vector<NamedArray> actor_state() const override { return {}; }
  Metrics update(const Batch& batch) override;
  MethodState checkpoint_state() const override;
  void restore(const std::vector<float>& parameters, const MethodState& state) override;
  std::string headline_metric() const override { return "success_rate"; }

 private:
  int seeded_;  // first member: seeds torch before the network is built
  LearnerGroup* group_;
  proto::A2CConfig a2c_;
  uint64_t total_env_steps_;
  uint64_t env_steps_ = 0;  // trained on so far by every rank (checkpointed): drives the lr decay
  float reward_scale_;
  env::ObservationLayout layout_;
  models::GoalPolicyNet net_;
  models::FlatParameters params_;
  models::FlatRmsProp optimizer_;
};

}  // namespace irvic::methods
