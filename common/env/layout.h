#pragma once
// What a generator produces: the world right after reset, before any step.
#include <optional>
#include <vector>

#include "common/env/grid.h"

namespace irvic::env {

// A MultiRoom room; top/size include the walls.
struct Room {
  Vec2 top;
  Vec2 size;
  Vec2 entry_door;  // equals `top` for the first room, which has no entry door
  std::optional<Vec2> exit_door;
};

struct Layout {
  Grid grid;
  Vec2 agent_pos = kNoPosition;
  int agent_dir = 0;
  Vec2 goal_pos = kNoPosition;  // kNoPosition when the world has no goal
  std::vector<Room> rooms;      // MultiRoom only, in generation order

  bool has_goal() const { return goal_pos != kNoPosition; }
};

}  // namespace irvic::env
