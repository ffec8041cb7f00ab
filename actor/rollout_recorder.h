#pragma once
// Copies what the envs produce into a rollout's common fields.
#include "common/env/vector_env.h"
#include "common/methods/method.h"
#include "common/rollout/rollout.h"

namespace irvic::actor {

class RolloutRecorder {
 public:
  RolloutRecorder(const env::VectorEnv& envs, rollout::Rollout& rollout);

  // Observation fields of step t (0..T): views, directions, positions, goals.
  void record_observation(int t);
  // What step t did: actions, rewards, dones, and the episodes it finished.
  void record_step(int t, const int32_t* actions);
  // Scratch for the policy's actions, one per env.
  std::vector<int32_t>& actions() { return actions_buffer_; }

 private:
  const env::VectorEnv& envs_;
  rollout::Rollout& rollout_;
  int num_envs_;
  int view_cells_;
  uint8_t* views_;
  uint8_t* directions_;
  int16_t* positions_;
  int16_t* goals_;
  int16_t* end_positions_;
  uint8_t* actions_;
  float* rewards_;
  uint8_t* dones_;
  std::vector<int32_t> actions_buffer_;
};

// Samples one rollout of rollout.num_steps() steps from every env with the
// policy's current parameters (tagged `param_version`).
void collect_rollout(env::VectorEnv& envs, methods::ActorPolicy& policy, RolloutRecorder& recorder,
                     rollout::Rollout& rollout, uint64_t param_version);

}  // namespace irvic::actor
