#pragma once
// The network's view of an observation, written straight into caller-provided
// float buffers (no allocation):
//   image      one-hot type (11) + colour (6) + door state (3) per view cell,
//              channels first: [channel][vy][vx], 20 x V x V
//   direction  one-hot of 4
//   position   the agent's (x, y) cell, raw integers
//   goal       (goal - agent) / 25 in world axes; zeros when there is no goal
#include "common/env/gridworld.h"

namespace irvic::env {

constexpr int kCellChannels = kNumObjectTypes + kNumColours + kNumDoorStates;
constexpr float kGoalVectorScale = 25.0f;

struct ObservationLayout {
  explicit ObservationLayout(int view_size);

  int view_size;
  int image_offset = 0;
  int image_size;  // kCellChannels * V * V
  int direction_offset;
  int position_offset;
  int goal_offset;
  int size;  // floats per observation
};

class ObservationEncoder {
 public:
  explicit ObservationEncoder(int view_size);
  const ObservationLayout& layout() const { return layout_; }
  int size() const { return layout_.size; }

  // Writes layout().size floats.
  void encode(const GridWorld& world, float* out) const;
  // The same from an already observed view (x-major, as observe_view writes it).
  void encode(const Cell* view, int dir, Vec2 agent_pos, Vec2 goal_pos, float* out) const;

 private:
  ObservationLayout layout_;
};

}  // namespace irvic::env
