#pragma once
// M environments stepped as one batch, EnvPool style: step(actions) writes
// observations, rewards and flags into arrays allocated once, and resets every
// env whose episode ended (the observation is then the new episode's first).
#include <cstdint>
#include <memory>
#include <vector>

#include "common/env/encoding.h"
#include "common/env/env.h"
#include "common/env/layout_sets.h"

namespace irvic::env {

struct VectorEnvOptions {
  EnvSpec spec;
  int num_envs = 1;
  LayoutChoice layouts;
  uint64_t seed = 0;  // drives layout picks and spawn variants, per env
  size_t layout_cache_capacity = 16384;
};

class VectorEnv {
 public:
  explicit VectorEnv(const VectorEnvOptions& options);

  // Starts a new episode in every env and writes the observations.
  void reset_all();
  // `actions` holds num_envs() action indices.
  void step(const int32_t* actions);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  int observation_size() const { return encoder_.size(); }
  const ObservationLayout& observation_layout() const { return encoder_.layout(); }
  const EnvSpec& spec() const { return spec_; }

  // [num_envs][observation_size]
  const float* observations() const { return observations_.data(); }
  const float* rewards() const { return rewards_.data(); }
  const uint8_t* terminated() const { return terminated_.data(); }
  const uint8_t* truncated() const { return truncated_.data(); }
  // terminated or truncated: the env was reset after this step.
  const uint8_t* done() const { return done_.data(); }
  // MiniGrid view cells of the current observation, [num_envs][V*V] (x-major).
  const Cell* views() const { return views_.data(); }
  // Goal cell (x, y) of the current episode, (-1, -1) when there is none.
  const int32_t* goals() const { return goals_.data(); }
  // Agent cell (x, y) now, i.e. after the reset for envs that are done.
  const int32_t* positions() const { return positions_.data(); }
  // Agent cell at the end of the step, before any reset (the final state of a finished episode).
  const int32_t* step_end_positions() const { return step_end_positions_.data(); }
  // The observation right after the step, before any reset: where done(),
  // the finished episode's final observation, else observations()'s row.
  const float* step_end_observation(int i) const {
    return (done_[i] ? final_observations_.data() : observations_.data()) + static_cast<size_t>(i) * encoder_.size();
  }
  // Valid where done(): the finished episode's summed reward and length.
  const float* episode_returns() const { return episode_returns_.data(); }
  const int32_t* episode_lengths() const { return episode_lengths_.data(); }

  const Env& env(int i) const { return *envs_[i]; }
  LayoutPool& layouts() { return pool_; }

 private:
  void start_episode(int i);
  void write_observation(int i);

  EnvSpec spec_;
  ObservationEncoder encoder_;
  LayoutPool pool_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<Rng> pick_rngs_;
  std::vector<float> running_returns_;

  std::vector<float> observations_;
  std::vector<float> final_observations_;  // rows of envs done this step
  std::vector<Cell> views_;
  std::vector<int32_t> goals_;
  std::vector<float> rewards_;
  std::vector<uint8_t> terminated_, truncated_, done_;
  std::vector<int32_t> positions_, step_end_positions_;
  std::vector<float> episode_returns_;
  std::vector<int32_t> episode_lengths_;
};

}  // namespace irvic::env
