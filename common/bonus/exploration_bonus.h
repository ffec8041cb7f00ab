#pragma once
// The per-step exploration bonus of transfer runs, computed by actors for
// every env: kappa(s) * b(x) / sqrt(c(s)), with c the per-episode visit count
// (visit_counts.h) of the cell s each env's step reached, and b from the
// frozen model (state_bonus.h), or 1 for COUNT and HEURISTIC. b is scored on
// the reached state (the final one where the episode ended), or with
// scored_on BEFORE_ACTION on the observation the action was chosen on (the
// final one, and c = 1, where the episode ended: the authors' code).
// HEURISTIC's kappa is heuristic_kappa at doorways and room corners.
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
  // The frozen model's cache counts (zeros for COUNT and HEURISTIC).
  BonusCacheCounts cache_counts() const { return model_ ? model_->cache_counts() : BonusCacheCounts{}; }
  // After start(), before envs.step(): obs [n][size], the observations the
  // actions are chosen on.
  void before_step(const float* obs, int n);
  // After envs.step(): out[i] for each env.
  void after_step(const env::VectorEnv& envs, float* out);

 private:
  void mark_cells(const env::VectorEnv& envs, int i);
  // b(s) of the states the step reached (the final ones where episodes ended).
  void score_reached(const env::VectorEnv& envs, bool any_reset);
  // Where episodes ended, b of their final observations replaces the pre-action one.
  void score_final(const env::VectorEnv& envs);

  proto::BonusConfig config_;
  std::unique_ptr<StateBonusModel> model_;
  std::unique_ptr<EpisodeVisitCounts> counts_;
  int width_ = 0, height_ = 0;
  std::vector<uint8_t> heuristic_cells_;  // HEURISTIC: [env][y][x] of the current episode
  bool before_action_;                    // scored_on == BEFORE_ACTION
  std::vector<float> observations_;       // scratch: the observations the steps reached
  std::vector<float> values_;             // scratch: b(s)
  std::vector<int> ended_;                // scratch: envs whose episode ended this step
  std::vector<float> final_values_;       // scratch: b of their final observations
};

}  // namespace irvic::bonus
