#pragma once
// The goal-conditioned transfer policy trained with A2C
// (shared/design/algorithm.md section 4): recurrent, goal vector input,
// reward scale * R_e plus the exploration bonus (which actors compute, from a
// frozen model the learner serves) minus the max-entropy term.
#include <torch/torch.h>

#include "common/bonus/exploration_bonus.h"
#include "common/env/random.h"
#include "common/methods/goal/goal_policy_forward.h"
#include "common/methods/goal/goal_policy_net.h"
#include "common/methods/method.h"
#include "common/models/flat_parameters.h"

namespace irvic::methods {

constexpr const char* kInitialState = "h0";  // f32 [M][hidden]: GRU state before step 0
// f32 [T][M]: kappa(s) b(s) / sqrt(c(s)) of step t (0 without a bonus)
constexpr const char* kExplorationBonus = "exploration_bonus";
// u8 [M]: step 0 of env i is the first of an episode
constexpr const char* kStartsEpisode = "starts_episode";

class GoalActorPolicy final : public ActorPolicy {
 public:
  GoalActorPolicy(const proto::RunConfig& config, int num_envs, uint64_t seed,
                  const bonus::FrozenModel* frozen = nullptr);
  std::vector<rollout::FieldSpec> extra_fields() const override;
  std::string model_signature() const override;
  void set_parameters(const ParameterView& params) override;
  void begin_rollout(const env::VectorEnv& envs, rollout::Rollout& rollout) override;
  void act(const float* obs, int t, int32_t* actions, rollout::Rollout& rollout) override;
  void after_step(const env::VectorEnv& envs, int t, rollout::Rollout& rollout) override;

 private:
  env::ObservationLayout layout_;
  int num_envs_;
  std::string signature_;
  // The forward in Eigen (the LibTorch module's within 1e-5, pinned by
  // goal_policy_forward_test): no dispatch or autograd per step.
  inference::GoalPolicyForward forward_;
  inference::Matrix state_;  // [M, hidden]
  inference::Matrix log_probs_;  // [M, kNumActions] of the last step
  std::vector<uint8_t> starts_episode_;  // [M]: the next step is an episode's first
  env::Rng rng_;
  std::unique_ptr<bonus::ExplorationBonus> bonus_;  // none without a bonus
};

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
