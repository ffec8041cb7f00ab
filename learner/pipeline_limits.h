#pragma once
// Every size in the learner's rollout pipeline, derived in one place from
// runtime.max_policy_lag and a2c.batch_envs: the credits asked of actors, the
// queue, the shared-memory slots, the stale rule and what irvic-stats reports.
#include <cstdint>

#include "irvic/config.pb.h"

namespace irvic::learner {

struct PipelineLimits {
  int batch_envs = 0;      // envs per update
  int max_policy_lag = 0;  // versions a rollout may trail the learner and still be trained on

  // Rollouts of this many envs are queued or promised (credits) at once: one
  // batch per version a rollout may trail, and the one being sampled.
  int credit_target_envs() const { return (1 + max_policy_lag) * batch_envs; }
  // What arrives beyond this is dropped ("queue_full"): one batch more than
  // the credits ask for, and slack for late rollouts of reclaimed credits.
  int queue_capacity_envs() const { return credit_target_envs() + batch_envs + kLateRolloutSlack_envs; }
  // Parameter versions the shared-memory segment holds: those a queued or
  // promised rollout may use, and the one being written.
  int shared_parameter_slots() const { return max_policy_lag + 2; }
  // A rollout sampled with param_version is too old to train on at learner_version.
  bool stale(uint64_t learner_version, uint64_t param_version) const {
    return learner_version - param_version > static_cast<uint64_t>(max_policy_lag);
  }

  static constexpr int kLateRolloutSlack_envs = 4096;
};

inline PipelineLimits pipeline_limits(const proto::RunConfig& config) {
  return {config.a2c().batch_envs(), config.runtime().max_policy_lag()};
}

}  // namespace irvic::learner
