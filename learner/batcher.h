#pragma once
// Turns queued rollouts into one update batch: fields concatenated along the
// env axis, observations encoded from the raw views.
#include <memory>
#include <vector>

#include "common/env/encoding.h"
#include "common/methods/method.h"
#include "learner/rollout_queue.h"

namespace irvic::learner {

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
