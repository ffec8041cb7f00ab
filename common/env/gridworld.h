#pragma once
// MiniGrid's step dynamics on one world: actions, step counting, reward,
// termination and truncation (shared/design/minigrid_spec.md section 4).
#include "common/env/layout.h"

namespace irvic::env {

struct StepOutcome {
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
};

class GridWorld {
 public:
  // Starts an episode on a copy of the layout's world (no allocation once the
  // grid has reached this size).
  void load(const Layout& layout, int max_steps);

  // Applies one action. Stepping after the episode ended is allowed and does
  // what MiniGrid does (the counter keeps growing, the goal pays again).
  StepOutcome step(Action action);

  const Grid& grid() const { return grid_; }
  Grid& mutable_grid() { return grid_; }
  Vec2 agent_pos() const { return agent_pos_; }
  int agent_dir() const { return agent_dir_; }
  Vec2 goal_pos() const { return goal_pos_; }
  bool has_goal() const { return goal_pos_ != kNoPosition; }
  int step_count() const { return step_count_; }
  int max_steps() const { return max_steps_; }
  Vec2 front_pos() const { return agent_pos_ + kForward[agent_dir_]; }

  void clear_goal() { goal_pos_ = kNoPosition; }
  void set_agent(Vec2 pos, int dir) {
    agent_pos_ = pos;
    agent_dir_ = dir;
  }

 private:
  Grid grid_;
  Vec2 agent_pos_ = kNoPosition;
  int agent_dir_ = 0;
  Vec2 goal_pos_ = kNoPosition;
  int step_count_ = 0;
  int max_steps_ = 1;
};

// MiniGrid's success reward, in IEEE double in exactly this order.
inline double success_reward(int step_count, int max_steps) {
  return 1.0 - 0.9 * (static_cast<double>(step_count) / static_cast<double>(max_steps));
}

}  // namespace irvic::env
