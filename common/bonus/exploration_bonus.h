#pragma once
// The per-step exploration bonus of transfer runs, computed by actors for
// every env: kappa(s) * b(s) / sqrt(c(s)) for the state s each env reached
// with its step (the final state where the episode ended), with c the
// per-episode visit count (visit_counts.h) and b from the frozen model
// (state_bonus.h), or 1 for COUNT and HEURISTIC. HEURISTIC's kappa is
// heuristic_kappa at doorways and room corners.
#include <memory>
#include <vector>

#include "common/bonus/state_bonus.h"
#include "common/bonus/visit_counts.h"
#include "common/env/vector_env.h"

namespace irvic::bonus {

class ExplorationBonus {
 public:
  ExplorationBonus(const proto::BonusConfig& config, std::unique_ptr<StateBonusModel> model);
  // Before the first step: the episodes the envs are in now.
  void start(const env::VectorEnv& envs);
  bool started() const { return counts_ != nullptr; }
  // After envs.step(): out[i] for each env.
  void after_step(const env::VectorEnv& envs, float* out);

 private:
  void mark_cells(const env::VectorEnv& envs, int i);

  proto::BonusConfig config_;
  std::unique_ptr<StateBonusModel> model_;
  std::unique_ptr<EpisodeVisitCounts> counts_;
  int width_ = 0, height_ = 0;
  std::vector<uint8_t> heuristic_cells_;  // HEURISTIC: [env][y][x] of the current episode
  std::vector<float> observations_;       // scratch: the observations the steps reached
  std::vector<float> values_;             // scratch: b(s)
};

}  // namespace irvic::bonus
