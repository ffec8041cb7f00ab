#pragma once
// Learner checkpoints as bytes (proto/irvic/checkpoint.proto).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/rollout/named_array.h"

namespace irvic::wire {

struct CheckpointData {
  std::string run_id;
  uint64_t version = 0;
  uint64_t env_steps = 0;
  uint64_t updates = 0;
  uint64_t episodes = 0;
  uint64_t dropped_rollouts = 0;
  double elapsed_s = 0.0;
  std::string model_signature;
  std::vector<float> parameters;
  std::vector<rollout::NamedArray> method_state;
  std::string config_text;
  std::array<uint64_t, 4> rng_state{};
};

std::string encode_checkpoint(const CheckpointData& data);
// Throws WireError for bytes that are not a complete checkpoint.
CheckpointData decode_checkpoint(const std::string& bytes);

}  // namespace irvic::wire
