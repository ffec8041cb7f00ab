#pragma once
// Turns queued rollouts into one update batch: fields concatenated along the
// env axis, observations encoded from the raw views.
#include <memory>
#include <vector>

#include "common/env/encoding.h"
#include "common/methods/method.h"
#include "common/wire/rollout_codec.h"
#include "irvic/wire.pb.h"

namespace irvic::learner {

struct QueuedRollout {
  int actor_id = -1;
  uint64_t param_version = 0;
  uint64_t sequence = 0;
  int num_envs = 0;
  std::unique_ptr<proto::Envelope> message;  // owns the bytes `view` points into
  wire::RolloutView view;
};

class Batcher {
 public:
  Batcher(std::vector<rollout::FieldSpec> specs, int num_steps, int view_size);
  methods::Batch& assemble(const std::vector<const QueuedRollout*>& parts);
  const std::vector<rollout::FieldSpec>& specs() const { return specs_; }

 private:
  std::vector<rollout::FieldSpec> specs_;
  int num_steps_;
  env::ObservationEncoder encoder_;
  std::unique_ptr<methods::Batch> batch_;
};

}  // namespace irvic::learner
