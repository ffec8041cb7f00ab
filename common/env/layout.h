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

// Index in `rooms` of the room whose interior (inside its walls) holds `p`;
// -1 for a doorway, a wall or a world without rooms.
inline int room_index(const std::vector<Room>& rooms, Vec2 p) {
  for (size_t r = 0; r < rooms.size(); ++r) {
    const Room& room = rooms[r];
    if (p.x > room.top.x && p.y > room.top.y && p.x < room.top.x + room.size.x - 1 && p.y < room.top.y + room.size.y - 1)
      return static_cast<int>(r);
  }
  return -1;
}

}  // namespace irvic::env
