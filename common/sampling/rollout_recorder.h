#pragma once
// Copies what the envs produce into a rollout's common fields.
#include "common/env/vector_env.h"
#include "common/rollout/rollout.h"

namespace irvic::sampling {

class RolloutRecorder {
 public:
  RolloutRecorder(const env::VectorEnv& envs, rollout::Rollout& rollout);

  // Observation fields of step t (0..T): views, directions, positions, goals.
  void record_observation(int t);
  // What step t did: actions, rewards, dones, and the episodes it finished.
  void record_step(int t, const int32_t* actions);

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
};

}  // namespace irvic::sampling
