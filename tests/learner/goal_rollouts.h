// Goal-task rollouts for learner tests, as the learner receives them: one
// actor's 8 envs, rollouts of 5 steps, encoded, validated and assembled into
// a batch.
#pragma once

#include <memory>
#include <vector>

#include "actor/rollout_recorder.h"
#include "common/config/run_config.h"
#include "common/methods/goal_a2c.h"
#include "learner/batcher.h"

namespace irvic::testing {

class GoalRollouts {
 public:
  static constexpr int kEnvs = 8, kSteps = 5;

  GoalRollouts(const proto::RunConfig& cfg, methods::GoalActorPolicy& policy)
      : policy_(policy),
        envs_(options(cfg)),
        specs_(fields(policy)),
        rollout_(specs_, kSteps, kEnvs),
        recorder_(envs_, rollout_),
        batcher_(specs_, kSteps, 3) {
    envs_.reset_all();
  }

  // Samples a rollout with the policy's current parameters, tagged `version`.
  methods::Batch& next(uint64_t version) {
    actor::collect_rollout(envs_, policy_, recorder_, rollout_, version);
    queued_.message = std::make_unique<proto::Envelope>();
    wire::encode_rollout(rollout_, queued_.message->mutable_rollout());
    queued_.view = wire::validate_rollout(queued_.message->rollout(), specs_, kSteps, kEnvs);
    queued_.num_envs = kEnvs;
    return batcher_.assemble({&queued_});
  }

  int episodes_in_last() const { return static_cast<int>(rollout_.episodes.size()); }

 private:
  static env::VectorEnvOptions options(const proto::RunConfig& cfg) {
    env::VectorEnvOptions vo;
    vo.spec = config::env_spec(cfg);
    vo.num_envs = kEnvs;
    vo.layouts = config::layout_choice(cfg);
    vo.seed = 3;
    return vo;
  }
  static std::vector<rollout::FieldSpec> fields(const methods::GoalActorPolicy& policy) {
    auto specs = rollout::common_fields(3);
    for (auto& f : policy.extra_fields()) specs.push_back(f);
    return specs;
  }

  methods::GoalActorPolicy& policy_;
  env::VectorEnv envs_;
  std::vector<rollout::FieldSpec> specs_;
  rollout::Rollout rollout_;
  actor::RolloutRecorder recorder_;
  learner::Batcher batcher_;
  learner::QueuedRollout queued_;
};

inline double metric(const methods::Metrics& m, const std::string& name) {
  for (const auto& [k, v] : m) {
    if (k == name) return v;
  }
  return -1;
}

}  // namespace irvic::testing
