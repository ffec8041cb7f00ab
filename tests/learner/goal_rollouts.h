// Goal-task rollouts for learner tests, as the learner receives them: one
// actor's 8 envs, rollouts of 5 steps, encoded, validated and assembled into
// a batch.
#pragma once

#include <memory>
#include <vector>

#include "common/config/run_config.h"
#include "common/sampling/sampler.h"
#include "common/wire/rollout_codec.h"
#include "learner/batcher.h"

namespace irvic::testing {

class GoalRollouts {
 public:
  static constexpr int kEnvs = 8, kSteps = 5;

  // `policy_seed`: the actor policy's sampled actions.
  GoalRollouts(const proto::RunConfig& cfg, uint64_t policy_seed)
      : sampler_(cfg, options(cfg, policy_seed)), batcher_(sampler_.fields(), kSteps, 3) {}

  // The actor policy the rollouts are sampled with.
  methods::ActorPolicy& policy() { return sampler_.policy(); }

  // Samples a rollout with the policy's current parameters, tagged `version`.
  methods::Batch& next(uint64_t version) {
    const rollout::Rollout& r = sampler_.collect(version);
    queued_.message = std::make_unique<proto::Envelope>();
    wire::encode_rollout(r, queued_.message->mutable_rollout());
    queued_.view = wire::validate_rollout(queued_.message->rollout(), sampler_.fields(), kSteps, kEnvs);
    queued_.num_envs = kEnvs;
    return batcher_.assemble({&queued_});
  }

  int episodes_in_last() { return static_cast<int>(sampler_.rollout().episodes.size()); }

 private:
  static sampling::SamplerOptions options(const proto::RunConfig& cfg, uint64_t policy_seed) {
    sampling::SamplerOptions so;
    so.num_envs = kEnvs;
    so.layouts = config::layout_choice(cfg);
    so.env_seed = 3;
    so.policy_seed = policy_seed;
    so.rollout_steps = kSteps;
    return so;
  }

  sampling::Sampler sampler_;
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
