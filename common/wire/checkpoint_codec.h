#pragma once
// Learner checkpoints as bytes (proto/irvic/checkpoint.proto).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/rollout/evaluation_result.h"
#include "common/rollout/method_state.h"

namespace irvic::wire {

// Held-out evaluation's best parameters by validation, and that validation.
struct BestByValidation {
  uint64_t version = 0;
  uint64_t env_steps = 0;
  rollout::EvaluationResult validation;
  std::vector<float> parameters;
};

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
  rollout::MethodState method_state;
  std::string config_text;
  std::array<uint64_t, 4> rng_state{};
  std::optional<BestByValidation> best_by_validation;
};

// The bytes of a checkpoint file: a header with the payload's length and
// CRC-32, then the protobuf payload.
std::string encode_checkpoint(const CheckpointData& data);
// Throws WireError for bytes that are not a complete checkpoint: truncated,
// failing the checksum, undecodable or missing fields. Files from before the
// header (a bare payload) are read unverified. A checkpoint
// from before best_by_validation had a field has it read from its
// method_state arrays (and removed from there).
CheckpointData decode_checkpoint(const std::string& bytes);

}  // namespace irvic::wire
