#pragma once
// What a held-out evaluation measured: episodes and the means over them.
// Written by the learner's evaluator, kept with the best parameters in the
// checkpoint.

namespace irvic::rollout {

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

}  // namespace irvic::rollout
