#pragma once
// Held-out evaluation of a goal-driven policy: one episode per env on the
// fixed layouts of a split (validation or test, in order), sampled actions,
// no exploration bonus. The same actor policy code as training.
#include <cstdint>
#include <string>

#include "common/env/layout_sets.h"
#include "common/methods/method.h"

namespace irvic::learner {

struct EvaluationResult {
  int episodes = 0;
  double success_rate = 0.0;
  double average_return = 0.0;
  double episode_length = 0.0;
};

class Evaluator {
 public:
  Evaluator(const proto::RunConfig& config, env::LayoutSplit split);
  // config.evaluation().episodes() episodes with these parameters; `seed`
  // drives the sampled actions, so a result is reproducible.
  EvaluationResult run(const methods::ParameterView& parameters, uint64_t seed) const;
  env::LayoutSplit split() const { return split_; }

 private:
  proto::RunConfig config_;
  env::LayoutSplit split_;
};

}  // namespace irvic::learner
