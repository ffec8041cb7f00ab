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
  // MultiRoom: mean number of rooms whose interior the agent entered (the
  // start room counts; N = the goal room was reached), a progress measure
  // where success is 0. 0 for worlds without rooms.
  double rooms_reached = 0.0;
};

// The action seed of the end-of-run test evaluation.
uint64_t final_test_seed(const proto::RunConfig& config);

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
