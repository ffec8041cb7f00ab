#pragma once
// The one place a policy steps envs: M envs (VectorEnv), the method's actor
// policy and the rollout it records into. The actor, the learner's held-out
// evaluation, the runtime benchmark and the tests all sample through it. It
// knows no transport and owns no seeds: callers name their random streams
// (common/env/seed_streams.h).
#include <cstdint>
#include <memory>
#include <vector>

#include "common/bonus/frozen_model.h"
#include "common/env/vector_env.h"
#include "common/methods/method.h"
#include "common/rollout/rollout.h"
#include "common/sampling/rollout_recorder.h"
#include "irvic/config.pb.h"

namespace irvic::sampling {

struct SamplerOptions {
  int num_envs = 1;
  env::LayoutChoice layouts;
  uint64_t env_seed = 0;     // the VectorEnv's: layout picks, spawns, cut-offs
  uint64_t policy_seed = 0;  // the policy's sampled actions (and options)
  int rollout_steps = 1;
  // A transfer run's bonus model as the learner served it (nullptr: none).
  const bonus::FrozenModel* frozen_model = nullptr;
};

// Where collect()'s time went, summed over its calls.
struct SamplingTimes {
  double policy_s = 0;  // the policy's act and after_step (its bonus included)
  double env_s = 0;     // the envs' steps
  double record_s = 0;  // writing the rollout
};

class Sampler {
 public:
  // The envs of config's env spec, reset, and methods::make_actor_policy's policy for config.
  Sampler(const proto::RunConfig& config, const SamplerOptions& options);
  // The recorder points into the envs and the rollout: a sampler stays where it was built.
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;

  // One rollout of rollout().num_steps() steps of every env with the policy's
  // current parameters, tagged `param_version` (the GRU state carries over
  // from the previous rollout).
  const rollout::Rollout& collect(uint64_t param_version);

  // Stepping without a record (held-out evaluation): begin() once, then one
  // step() per env step; each step is written as the rollout's step 0.
  void begin();
  void step();

  env::VectorEnv& envs() { return envs_; }
  const env::VectorEnv& envs() const { return envs_; }
  methods::ActorPolicy& policy() { return *policy_; }
  const methods::ActorPolicy& policy() const { return *policy_; }
  rollout::Rollout& rollout() { return rollout_; }
  const SamplingTimes& times() const { return times_; }
  // The rollout's fields: rollout::common_fields and the policy's extra ones.
  const std::vector<rollout::FieldSpec>& fields() const { return fields_; }

 private:
  env::VectorEnv envs_;
  std::unique_ptr<methods::ActorPolicy> policy_;
  std::vector<rollout::FieldSpec> fields_;
  rollout::Rollout rollout_;
  RolloutRecorder recorder_;
  std::vector<int32_t> actions_;
  SamplingTimes times_;
};

// The VectorEnv options of config's env spec.
env::VectorEnvOptions vector_env_options(const proto::RunConfig& config, int num_envs, const env::LayoutChoice& layouts,
                                         uint64_t seed);

}  // namespace irvic::sampling
