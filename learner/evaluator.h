#pragma once
// Held-out evaluation of a goal-driven policy: one episode per env on the
// fixed layouts of a split (validation or test, in order) or on a given list,
// sampled actions, no exploration bonus, no random cut-off. The same actor
// policy code as training.
#include <cstdint>
#include <string>

#include "common/env/layout_sets.h"
#include "common/methods/method.h"
#include "common/rollout/evaluation_result.h"

namespace irvic::learner {

using rollout::EvaluationResult;

// The action seed of the end-of-run test evaluation.
uint64_t final_test_seed(const proto::RunConfig& config);

class Evaluator {
 public:
  // The fixed layouts of a split of the run's env.
  Evaluator(const proto::RunConfig& config, env::LayoutSplit split);
  // Any layouts of the run's env (e.g. a list of seeds chosen after training).
  Evaluator(const proto::RunConfig& config, const env::LayoutChoice& layouts);
  // config.evaluation().episodes() episodes with these parameters; `seed`
  // drives the sampled actions, so a result is reproducible.
  EvaluationResult run(const methods::ParameterView& parameters, uint64_t seed) const;

 private:
  proto::RunConfig config_;
  env::LayoutChoice layouts_;
  uint64_t env_seed_;  // drives the envs' spawn variants
};

}  // namespace irvic::learner
