#pragma once
// The actor's half of the goal-conditioned transfer policy: the Eigen forward
// (torch-free), action sampling and the exploration bonus of each step.
#include <memory>
#include <string>
#include <vector>

#include "common/bonus/exploration_bonus.h"
#include "common/env/random.h"
#include "common/methods/goal/goal_policy_forward.h"
#include "common/methods/method.h"

namespace irvic::methods {

constexpr const char* kInitialState = "h0";  // f32 [M][hidden]: GRU state before step 0
// f32 [T][M]: kappa(s) b(s) / sqrt(c(s)) of step t (0 without a bonus)
constexpr const char* kExplorationBonus = "exploration_bonus";
// u8 [M]: step 0 of env i is the first of an episode
constexpr const char* kStartsEpisode = "starts_episode";

// The rollout fields of the goal methods beyond rollout::common_fields().
std::vector<rollout::FieldSpec> goal_fields(int hidden);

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
  BonusCosts bonus_costs() const override;

 private:
  env::ObservationLayout layout_;
  int num_envs_;
  // The forward in Eigen (the LibTorch module's within 1e-5, pinned by
  // goal_policy_forward_test): no dispatch or autograd per step.
  inference::GoalPolicyForward forward_;
  std::string signature_;  // model_signature(), written once (the actor checks every version against it)
  inference::Matrix state_;  // [M, hidden]
  inference::Matrix log_probs_;  // [M, kNumActions] of the last step
  std::vector<uint8_t> starts_episode_;  // [M]: the next step is an episode's first
  env::Rng rng_;
  std::unique_ptr<bonus::ExplorationBonus> bonus_;  // none without a bonus
  double bonus_s_ = 0;  // time in bonus_'s calls
};

}  // namespace irvic::methods
